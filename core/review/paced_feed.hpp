#pragma once
// A synthetic performance fed into a hub whose recorder is attached, stamped
// as if it happened at the real rates, but delivered as fast as the
// recorder's queues accept it (it waits whenever a queue is half full, so
// nothing is dropped). Long episodes for the review benchmark and test
// episodes with known content are recorded through the real recorder this
// way, in less than real time. The grasp pattern matches the synthetic rig's:
// the robot-side unit falls short of the human one while the hand is closed.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/stream/stream_hub.hpp"

namespace seedumi {

// Fills width*height BGR24 pixels of frame `frame_index` taken at t_s.
using FramePainter = std::function<void(std::uint8_t* bgr, int width, int height,
                                        std::int64_t frame_index, double t_s)>;

struct PacedFeedSpec {
  TimeNs duration_ns = 3'000'000'000;
  double encoder_rate_hz = 1000.0;  // both units, commands and joint state
  double pose_rate_hz = 200.0;
  double camera_fps = 30.0;  // 0: no frames
  int width = 800;
  int height = 800;
  FramePainter painter;  // empty: mid-grey frames
  double grasp_period_s = 4.0;
  std::vector<TimeNs> mark_offsets_ns;  // operator marks, relative to start_host_ns
};

// Samples are stamped start_host_ns + their offset (host and device time).
// ConfigError when no recorder is attached or the spec is unusable; the
// progress callback gets the fraction fed and may return false to cancel.
void feed_paced_episode(StreamHub& hub, TimeNs start_host_ns, const PacedFeedSpec& spec,
                        const std::function<bool(double fraction)>& progress = {});

// The joint angles the feed gives each side at offset t (for tests).
JointVector paced_human_angles(double t_s, double grasp_period_s);
JointVector paced_robot_angles(double t_s, double grasp_period_s);

}  // namespace seedumi
