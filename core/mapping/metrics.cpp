#include "core/mapping/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace seedumi {
namespace {

struct Accumulator {
  JointVector sq{};
  TrackingErrorStats stats;
  double total_sq = 0.0;
  void add(std::size_t j, double err) {
    sq[j] += err * err;
    stats.max_abs_rad[j] = std::max(stats.max_abs_rad[j], std::abs(err));
    ++stats.samples[j];
  }
  TrackingErrorStats finish() {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      total_sq += sq[j];
      stats.overall_samples += stats.samples[j];
      stats.rmse_rad[j] =
          stats.samples[j] ? std::sqrt(sq[j] / static_cast<double>(stats.samples[j])) : 0.0;
      stats.overall_max_abs_rad = std::max(stats.overall_max_abs_rad, stats.max_abs_rad[j]);
    }
    stats.overall_rmse_rad = stats.overall_samples
                                 ? std::sqrt(total_sq / static_cast<double>(stats.overall_samples))
                                 : 0.0;
    return stats;
  }
};

// First differences, mean-removed: correlating velocities rather than
// positions gives a sharp peak even for slow postures and is blind to offsets
// and drift. Non-finite neighbours give 0.
std::vector<double> centred_differences(std::span<const JointVector> trace, std::size_t j) {
  std::vector<double> out(trace.size(), 0.0);
  double sum = 0.0;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    const double d = trace[i][j] - trace[i - 1][j];
    out[i] = std::isfinite(d) ? d : 0.0;
    sum += out[i];
  }
  if (trace.size() > 1) {
    const double mean = sum / static_cast<double>(trace.size() - 1);
    for (std::size_t i = 1; i < trace.size(); ++i) out[i] -= mean;
  }
  return out;
}

}  // namespace

double contact_excess_rad(double contact_rmse_rad, double free_rmse_rad) {
  return std::sqrt(
      std::max(0.0, contact_rmse_rad * contact_rmse_rad - free_rmse_rad * free_rmse_rad));
}

std::vector<std::uint8_t> hold_flags(std::span<const double> t_s,
                                     std::span<const JointVector> human_rad, const HoldRule& rule) {
  if (t_s.size() != human_rad.size())
    throw ConfigError("hold flags: " + std::to_string(t_s.size()) + " times for " +
                      std::to_string(human_rad.size()) + " samples");
  if (!(rule.window_s > 0.0) || !(rule.max_speed_rad_s > 0.0))
    throw ConfigError("hold flags: window_s and max_speed_rad_s must be > 0");
  for (std::size_t i = 1; i < t_s.size(); ++i)
    if (!(t_s[i] > t_s[i - 1]))
      throw ConfigError("hold flags: times must strictly increase (sample " + std::to_string(i) +
                        ")");
  std::vector<std::uint8_t> out(t_s.size(), 0);
  const double half = rule.window_s / 2.0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const auto lo = static_cast<std::size_t>(
        std::lower_bound(t_s.begin(), t_s.end(), t_s[i] - half) - t_s.begin());
    const auto hi = static_cast<std::size_t>(
        std::upper_bound(t_s.begin(), t_s.end(), t_s[i] + half) - t_s.begin() - 1);
    const double span_s = t_s[hi] - t_s[lo];
    if (!(span_s > 0.0)) continue;
    bool still = true;
    for (std::size_t j = 0; still && j < kJointCount; ++j) {
      const double d = human_rad[hi][j] - human_rad[lo][j];
      if (std::isfinite(d)) still = std::abs(d) <= rule.max_speed_rad_s * span_s;
    }
    out[i] = still ? 1U : 0U;
  }
  return out;
}

nlohmann::json to_json(const HoldRule& rule) {
  return {{"window_s", rule.window_s}, {"max_speed_rad_s", rule.max_speed_rad_s}};
}

TrackingMetrics tracking_metrics(std::span<const JointVector> human_rad,
                                 std::span<const JointVector> robot_rad,
                                 std::span<const std::uint8_t> contact,
                                 const TrackingMetricsOptions& options,
                                 std::span<const std::uint8_t> hold) {
  if (human_rad.size() != robot_rad.size()) {
    throw ConfigError("tracking metrics: " + std::to_string(human_rad.size()) +
                      " human samples but " + std::to_string(robot_rad.size()) + " robot samples");
  }
  if (!contact.empty() && contact.size() != human_rad.size()) {
    throw ConfigError("tracking metrics: " + std::to_string(contact.size()) +
                      " contact flags for " + std::to_string(human_rad.size()) + " samples");
  }
  if (!hold.empty() && hold.size() != human_rad.size()) {
    throw ConfigError("tracking metrics: " + std::to_string(hold.size()) + " hold flags for " +
                      std::to_string(human_rad.size()) + " samples");
  }
  if (!(options.sample_period_s > 0.0) || !(options.max_lag_s >= 0.0) ||
      !std::isfinite(options.max_lag_s)) {
    throw ConfigError("tracking metrics: sample_period_s must be > 0 and max_lag_s >= 0");
  }
  TrackingMetrics m;
  m.sample_period_s = options.sample_period_s;
  m.max_lag_s = options.max_lag_s;

  Accumulator all;
  Accumulator free_space;
  Accumulator in_contact;
  Accumulator holding;
  Accumulator moving;
  for (std::size_t i = 0; i < human_rad.size(); ++i) {
    const bool touching = !contact.empty() && contact[i] != 0;
    const bool still = !hold.empty() && hold[i] != 0;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double err = robot_rad[i][j] - human_rad[i][j];
      if (!std::isfinite(err)) continue;
      all.add(j, err);
      (touching ? in_contact : free_space).add(j, err);
      (still ? holding : moving).add(j, err);
    }
  }
  m.all = all.finish();
  m.free_space = free_space.finish();
  m.contact = in_contact.finish();
  m.hold = holding.finish();
  m.moving = moving.finish();
  for (std::size_t j = 0; j < kJointCount; ++j)
    if (m.contact.samples[j] > 0 && m.free_space.samples[j] > 0)
      m.contact_excess.rad[j] = contact_excess_rad(m.contact.rmse_rad[j], m.free_space.rmse_rad[j]);
  if (m.contact.overall_samples > 0 && m.free_space.overall_samples > 0)
    m.contact_excess.overall_rad =
        contact_excess_rad(m.contact.overall_rmse_rad, m.free_space.overall_rmse_rad);

  // Normalised cross-correlation of the velocities over the overlap at each
  // lag; the peak's lag is how far the robot trails the human.
  const auto n = static_cast<std::ptrdiff_t>(human_rad.size());
  const auto window = std::min<std::ptrdiff_t>(
      static_cast<std::ptrdiff_t>(std::llround(options.max_lag_s / options.sample_period_s)),
      n / 2);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::vector<double> h = centred_differences(human_rad, j);
    const std::vector<double> r = centred_differences(robot_rad, j);
    double best = -2.0;
    std::ptrdiff_t best_lag = 0;
    for (std::ptrdiff_t lag = -window; lag <= window; ++lag) {
      double hr = 0.0;
      double hh = 0.0;
      double rr = 0.0;
      const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, -lag);
      const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(n, n - lag);
      for (std::ptrdiff_t t = lo; t < hi; ++t) {
        const double a = h[static_cast<std::size_t>(t)];
        const double b = r[static_cast<std::size_t>(t + lag)];
        hr += a * b;
        hh += a * a;
        rr += b * b;
      }
      if (hh <= 1e-18 || rr <= 1e-18) continue;
      const double c = hr / std::sqrt(hh * rr);
      if (c > best) {
        best = c;
        best_lag = lag;
      }
    }
    m.lag.valid[j] = best > -2.0;
    m.lag.lag_s[j] = m.lag.valid[j] ? static_cast<double>(best_lag) * options.sample_period_s : 0.0;
    m.lag.peak_correlation[j] = m.lag.valid[j] ? best : 0.0;
  }
  return m;
}

nlohmann::json to_json(const TrackingErrorStats& s) {
  nlohmann::json joints = nlohmann::json::object();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    joints[std::string(HandLayout::wuji().joint(j).name)] = {
        {"rmse_rad", s.rmse_rad[j]}, {"max_abs_rad", s.max_abs_rad[j]}, {"samples", s.samples[j]}};
  }
  return {{"overall",
           {{"rmse_rad", s.overall_rmse_rad},
            {"max_abs_rad", s.overall_max_abs_rad},
            {"samples", s.overall_samples}}},
          {"joints", joints}};
}

nlohmann::json to_json(const TrackingMetrics& m) {
  nlohmann::json lag = nlohmann::json::object();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    lag[std::string(HandLayout::wuji().joint(j).name)] = {
        {"lag_s", m.lag.lag_s[j]},
        {"peak_correlation", m.lag.peak_correlation[j]},
        {"valid", m.lag.valid[j]}};
  }
  nlohmann::json excess = nlohmann::json::object();
  for (std::size_t j = 0; j < kJointCount; ++j)
    excess[std::string(HandLayout::wuji().joint(j).name)] = m.contact_excess.rad[j];
  return {{"format", "seedumi.tracking_metrics"},
          {"version", 2},
          {"sample_period_s", m.sample_period_s},
          {"max_lag_s", m.max_lag_s},
          {"all", to_json(m.all)},
          {"free_space", to_json(m.free_space)},
          {"contact", to_json(m.contact)},
          {"hold", to_json(m.hold)},
          {"moving", to_json(m.moving)},
          {"contact_excess", {{"overall_rad", m.contact_excess.overall_rad}, {"joints", excess}}},
          {"lag", lag}};
}

}  // namespace seedumi
