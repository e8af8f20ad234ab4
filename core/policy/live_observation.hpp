#pragma once
// The policy's observation built from live streams during a rollout, by the
// export's own rules (EpisodeSampler, core/export/episode_samples.hpp) and
// its one ObservationBuilder, so that what a policy is fed at tick k is what
// it was trained on for sample k:
//   t_k     t0 + k / fps (tick_time_ns), t0 the rollout's start
//   image   the last frame captured at or before t_k
//   e_t     the encoders interpolated linearly at t_k; a channel whose error
//           flag is set is NaN
//   wrist   the pose at t_k (position linear, orientation slerp); the pose at
//           t0 is the "first" pose of RelativeToFirst
// Interpolating at t_k needs the first encoder (and pose) sample after t_k, so
// tick k is ready one sample period after t_k (1 ms at the exoskeleton's
// 1 kHz); ready() says when. Nothing is extrapolated. One thread at a time.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "core/export/resample.hpp"
#include "core/export/sample_contract.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

class LiveObservation {
 public:
  // ConfigError for bad options. Times are on one clock, the caller's (the
  // rollout's host time, or episode-relative time in a playback).
  LiveObservation(const SampleOptions& options, TimeNs t0_ns);

  void push_encoders(TimeNs t_ns, const JointVector& angle_rad, std::uint32_t error_flags);
  void push_pose(TimeNs t_ns, const Pose& pose);
  // Copies the frame (any size, BGR or RGB as `frame.order` says).
  void push_frame(TimeNs t_ns, const ImageView& frame);

  TimeNs tick_ns(std::int64_t k) const { return tick_time_ns(t0_ns_, k, options_.fps); }
  // Every stream the observation needs has a sample at or after t_k, and a frame at or before it.
  bool ready(std::int64_t k) const;
  // Builds tick k into `out`; ConfigError when !ready(k) or k goes backwards.
  void build(std::int64_t k, ObservationSample& out);
  const std::optional<Pose>& first_wrist_pose() const { return first_pose_; }

 private:
  struct Frame {
    TimeNs t_ns = 0;
    int width = 0;
    int height = 0;
    PixelOrder order = PixelOrder::Bgr;
    std::vector<std::uint8_t> pixels;
  };
  Pose pose_at(TimeNs t) const;

  SampleOptions options_;
  TimeNs t0_ns_;
  ObservationBuilder builder_;
  std::deque<TimeNs> enc_t_;
  std::deque<double> enc_v_;  // kJointCount per row
  std::deque<TimeNs> pose_t_;
  std::deque<Pose> poses_;
  std::deque<Frame> frames_;  // the latest two: a tick uses the last at or before it
  std::optional<Pose> first_pose_;
  std::int64_t next_k_ = 0;
};

}  // namespace seedumi
