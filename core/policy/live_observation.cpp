#include "core/policy/live_observation.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

// Samples older than this before the newest tick built are dropped: memory stays bounded.
constexpr TimeNs kKeepNs = 200 * kNsPerMs;

template <typename T>
std::span<const T> as_span(const std::vector<T>& v) {
  return std::span<const T>(v);
}

}  // namespace

LiveObservation::LiveObservation(const SampleOptions& options, TimeNs t0_ns)
    : options_(options), t0_ns_(t0_ns), builder_(options) {}

void LiveObservation::push_encoders(TimeNs t, const JointVector& angle, std::uint32_t flags) {
  if (!enc_t_.empty() && t <= enc_t_.back()) return;  // as the sampler: no repeated times
  enc_t_.push_back(t);
  for (std::size_t j = 0; j < kJointCount; ++j)
    enc_v_.push_back(((flags >> j) & 1U) ? std::numeric_limits<double>::quiet_NaN() : angle[j]);
}

void LiveObservation::push_pose(TimeNs t, const Pose& pose) {
  if (!pose_t_.empty() && t <= pose_t_.back()) return;
  pose_t_.push_back(t);
  poses_.push_back(pose);
}

void LiveObservation::push_frame(TimeNs t, const ImageView& frame) {
  if (!frames_.empty() && t <= frames_.back().t_ns) return;
  Frame f;
  f.t_ns = t;
  f.width = frame.width;
  f.height = frame.height;
  f.order = frame.order;
  const std::size_t row = static_cast<std::size_t>(frame.width) * 3;
  const std::size_t stride = frame.row_stride_bytes ? frame.row_stride_bytes : row;
  f.pixels.resize(row * static_cast<std::size_t>(frame.height));
  for (int y = 0; y < frame.height; ++y)
    std::copy_n(frame.pixels + static_cast<std::size_t>(y) * stride, row,
                f.pixels.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row));
  frames_.push_back(std::move(f));
}

bool LiveObservation::ready(std::int64_t k) const {
  const TimeNs t = tick_ns(k);
  if (enc_t_.empty() || enc_t_.front() > t || enc_t_.back() < t) return false;
  // The pose always: RelativeToFirst actions are decoded against the pose at t0.
  if (pose_t_.empty() || pose_t_.front() > t || pose_t_.back() < t) return false;
  return !frames_.empty() && frames_.front().t_ns <= t;
}

Pose LiveObservation::pose_at(TimeNs t) const {
  const std::vector<TimeNs> times(pose_t_.begin(), pose_t_.end());
  const Bracket b = bracket_at(times, t);
  if (b.lo == b.hi) {
    Pose p = poses_[b.lo];
    p.orientation_wxyz = normalized(p.orientation_wxyz);
    return p;
  }
  return interpolate_pose(poses_[b.lo], poses_[b.hi], b.alpha);
}

void LiveObservation::build(std::int64_t k, ObservationSample& out) {
  if (k < next_k_)
    throw ConfigError("live observation: tick " + std::to_string(k) + " after tick " +
                      std::to_string(next_k_ - 1));
  if (!ready(k))
    throw ConfigError("live observation: tick " + std::to_string(k) +
                      " is not ready (a stream has not reached it)");
  const TimeNs t = tick_ns(k);
  if (!first_pose_) first_pose_ = pose_at(tick_ns(0));
  // Drop what no later tick can use (keeping the last sample at or before t).
  const auto trim = [t](auto& times, auto& values, std::size_t width) {
    while (times.size() > 2 && times[1] <= t && times.front() < t - kKeepNs) {
      times.pop_front();
      values.erase(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(width));
    }
  };
  trim(enc_t_, enc_v_, kJointCount);
  trim(pose_t_, poses_, 1);
  while (frames_.size() > 1 && frames_[1].t_ns <= t) frames_.pop_front();

  ObservationInputs in;
  const std::vector<TimeNs> et(enc_t_.begin(), enc_t_.end());
  const std::vector<double> ev(enc_v_.begin(), enc_v_.end());
  interpolate_linear(as_span(et), as_span(ev), kJointCount, t, in.encoders_rad);
  in.wrist_pose = pose_at(t);
  in.first_wrist_pose = first_pose_;
  const Frame& f = frames_.front();
  in.frame = {f.pixels.data(), f.width, f.height, 0, f.order};
  builder_.build(in, out);
  next_k_ = k + 1;
}

}  // namespace seedumi
