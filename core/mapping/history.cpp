#include "core/mapping/history.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace seedumi {

std::string history_memory_name(HistoryMemory memory) {
  switch (memory) {
    case HistoryMemory::Off:
      return "off";
    case HistoryMemory::ContactOnset:
      return "contact-onset";
  }
  return "unknown";
}

std::optional<HistoryMemory> history_memory_from_name(std::string_view name) {
  for (const HistoryMemory m : {HistoryMemory::Off, HistoryMemory::ContactOnset})
    if (name == history_memory_name(m)) return m;
  return std::nullopt;
}

void HistoryConfig::validate() const {
  if (memory != HistoryMemory::Off && memory != HistoryMemory::ContactOnset)
    throw ConfigError("history: memory must be off or contact-onset");
  if (!std::isfinite(onset_time_cap_s) || onset_time_cap_s <= 0.0)
    throw ConfigError("history: onset_time_cap_s must be finite and > 0");
  if (!std::isfinite(long_difference_s) || long_difference_s <= 0.0)
    throw ConfigError("history: long_difference_s must be finite and > 0");
  if (history_length > 64) {
    throw ConfigError("history: history_length must be at most 64, got " +
                      std::to_string(history_length));
  }
  if (!std::isfinite(direction_deadband_rad) || direction_deadband_rad < 0.0) {
    throw ConfigError("history: direction_deadband_rad must be finite and >= 0");
  }
  if (!std::isfinite(gap_threshold_s) || gap_threshold_s <= 0.0) {
    throw ConfigError("history: gap_threshold_s must be finite and > 0");
  }
}

bool DirectionTracker::update(double value_rad) {
  if (!started_) {
    started_ = true;
    extremum_rad_ = value_rad;
    return closing_;
  }
  if (closing_) {
    if (value_rad > extremum_rad_) {
      extremum_rad_ = value_rad;
    } else if (extremum_rad_ - value_rad > deadband_rad_) {
      closing_ = false;
      extremum_rad_ = value_rad;
    }
  } else {
    if (value_rad < extremum_rad_) {
      extremum_rad_ = value_rad;
    } else if (value_rad - extremum_rad_ > deadband_rad_) {
      closing_ = true;
      extremum_rad_ = value_rad;
    }
  }
  return closing_;
}

HistoryBuilder::HistoryBuilder(HistoryConfig config) : config_(config) {
  config_.validate();
  past_.assign(config_.history_length, JointVector{});
  direction_.fill(DirectionTracker(config_.direction_deadband_rad));
  out_.values.assign(feature_count(), 0.0);
  // Room for L at 1 kHz and some jitter, so the live path does not grow the ring.
  if (config_.memory == HistoryMemory::ContactOnset)
    long_.resize(static_cast<std::size_t>(std::ceil(config_.long_difference_s * 1000.0)) + 16);
}

void HistoryBuilder::reset() {
  past_size_ = 0;
  past_head_ = 0;
  has_previous_ = false;
  for (auto& d : direction_) d.reset();
  onset_.fill(Onset{});
  long_head_ = 0;
  long_size_ = 0;
}

void HistoryBuilder::push_memory(double t_s, const JointVector& e, const double* dir, double* out) {
  // Onsets: mirrors DirectionTracker, whose extremum while opening is the running low.
  for (std::size_t j = 0; j < kJointCount; ++j) {
    Onset& o = onset_[j];
    const bool closing = dir[j] > 0.5;
    if (!has_previous_) {
      o = {e[j], t_s, e[j], t_s, closing};
    } else if (closing && !o.was_closing) {
      o.onset_rad = o.low_rad;  // the closing began at the low before the bit turned
      o.onset_t_s = o.low_t_s;
    } else if (!closing && (o.was_closing || e[j] < o.low_rad)) {
      o.low_rad = e[j];
      o.low_t_s = t_s;
    }
    o.was_closing = closing;
    out[j] = e[j] - o.onset_rad;
    out[kJointCount + j] = std::min(t_s - o.onset_t_s, config_.onset_time_cap_s);
  }
  // e_{t-L}: drop the oldest reading while the next one is at or before t - L.
  const std::size_t cap = long_.size();
  const double horizon_s = t_s - config_.long_difference_s;
  while (long_size_ >= 2 && long_[(long_head_ + 1) % cap].t_s <= horizon_s) {
    long_head_ = (long_head_ + 1) % cap;
    --long_size_;
  }
  const JointVector& then = long_size_ > 0 ? long_[long_head_].e : e;
  for (std::size_t j = 0; j < kJointCount; ++j) out[2 * kJointCount + j] = e[j] - then[j];
  if (long_size_ == cap) {  // a stream denser than 1 kHz: grow, oldest first
    std::vector<TimedRow> grown(std::max<std::size_t>(16, 2 * cap));
    for (std::size_t i = 0; i < long_size_; ++i) grown[i] = long_[(long_head_ + i) % cap];
    long_ = std::move(grown);
    long_head_ = 0;
  }
  long_[(long_head_ + long_size_) % long_.size()] = {t_s, e};
  ++long_size_;
}

const HistoryFeatures& HistoryBuilder::push(const TimedEncoderReading& reading) {
  if (!std::isfinite(reading.t_s)) throw FormatError("history: sample time is not finite");
  if (has_previous_ && !(reading.t_s > previous_t_s_)) {
    throw FormatError("history: sample time " + std::to_string(reading.t_s) +
                      " s does not follow the previous one (" + std::to_string(previous_t_s_) +
                      " s)");
  }
  const std::size_t k = config_.history_length;
  JointVector e = reading.encoder_rad;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool missing = !std::isfinite(e[j]);
    // A joint missing before any valid value reads 0 (the design zero).
    if (missing) e[j] = has_previous_ ? previous_rad_[j] : 0.0;
    out_.held[j] = missing;
  }
  const double dt_s = has_previous_ ? reading.t_s - previous_t_s_ : 0.0;
  out_.gap = has_previous_ && dt_s > config_.gap_threshold_s;
  out_.warm = past_size_ >= k;

  double* v = out_.values.data();
  for (std::size_t j = 0; j < kJointCount; ++j) v[j] = e[j];
  // Slot i (1..K) is e_{t-i}; before K samples exist it repeats the oldest one
  // (or e_t itself for the first sample).
  for (std::size_t i = 1; i <= k; ++i) {
    const JointVector* src = &e;
    if (past_size_ > 0) {
      const std::size_t back = std::min(i, past_size_) - 1;  // 0 = newest
      src = &past_[(past_head_ + k - back) % k];
    }
    for (std::size_t j = 0; j < kJointCount; ++j) v[i * kJointCount + j] = (*src)[j];
  }
  double* vel = v + (k + 1) * kJointCount;
  double* dir = v + (k + 2) * kJointCount;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    vel[j] = (has_previous_ && !out_.held[j]) ? (e[j] - previous_rad_[j]) / dt_s : 0.0;
    const bool closing = out_.held[j] ? direction_[j].closing() : direction_[j].update(e[j]);
    dir[j] = closing ? 1.0 : 0.0;
  }
  if (config_.memory == HistoryMemory::ContactOnset)
    push_memory(reading.t_s, e, dir, dir + kJointCount);

  if (k > 0) {
    past_head_ = past_size_ == 0 ? 0 : (past_head_ + 1) % k;
    past_[past_head_] = e;
    past_size_ = std::min(past_size_ + 1, k);
  }
  has_previous_ = true;
  previous_t_s_ = reading.t_s;
  previous_rad_ = e;
  return out_;
}

HistoryMatrix build_history(std::span<const TimedEncoderReading> trace,
                            const HistoryConfig& config) {
  HistoryBuilder builder(config);
  HistoryMatrix m;
  m.rows = trace.size();
  m.cols = builder.feature_count();
  m.values.reserve(m.rows * m.cols);
  m.gap.reserve(m.rows);
  m.warm.reserve(m.rows);
  for (std::size_t r = 0; r < trace.size(); ++r) {
    const HistoryFeatures& f = builder.push(trace[r]);
    m.values.insert(m.values.end(), f.values.begin(), f.values.end());
    m.gap.push_back(f.gap);
    m.warm.push_back(f.warm);
    for (bool h : f.held) m.held_values += h ? 1U : 0U;
  }
  return m;
}

}  // namespace seedumi
