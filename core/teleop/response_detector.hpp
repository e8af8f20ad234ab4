#pragma once
// Measures command -> robot response latency on a live teleoperation stream,
// from what the host sees: the commands it issued and the robot-worn
// exoskeleton's encoder samples (host receive stamps). Deterministic; time is
// passed in.
//
// A continuously moving robot gives no clean "first sample that reflects this
// command", so only motion onsets count, per joint: the command has stayed
// within `still_band_rad` of an anchor for `quiet_ns` (the robot has settled
// there too), then leaves the band (the onset: the robot's measured position
// then is the baseline) and goes on to move `onset_rad` (a real motion, not
// mapping noise). The command's crossing is the first command more than
// `response_rad` from the anchor; the robot's response is the first measured
// sample more than `response_rad` from the baseline, the first that reflects
// the command. Latency = response - crossing (both host stamps): a pure delay
// gives exactly the delay; servo lag adds what it costs at that amplitude.
// Measurements are in command space (the hand's joint positions), so one
// threshold serves both sides. Onsets with no response within `timeout_ns`
// (blocked by an object, a limp hand) are counted and dropped. docs/TELEOP.md.
#include <array>
#include <cstdint>

#include "core/hand/hand_layout.hpp"
#include "core/teleop/teleop_stats.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

struct ResponseDetectorConfig {
  double still_band_rad = 0.003;
  TimeNs quiet_ns = 30 * kNsPerMs;
  double onset_rad = 0.02;
  double response_rad = 0.005;  // above the robot unit's noise and 14-bit step
  TimeNs timeout_ns = 500 * kNsPerMs;
  void validate() const;  // ConfigError naming the field
};

class ResponseDetector {
 public:
  explicit ResponseDetector(ResponseDetectorConfig config = {});

  // A command issued to the hand at `issued_ns`, made from a human sample
  // received at `origin_ns` (host clock both).
  void on_command(const JointVector& command_rad, TimeNs issued_ns, TimeNs origin_ns);
  // The robot's measured joint positions (its encoders), stamped on the host at `host_ns`.
  void on_robot_position(const JointVector& position_rad, TimeNs host_ns);
  void reset();

  const LatencyRecorder& command_to_response() const { return command_to_response_; }
  const LatencyRecorder& sample_to_response() const { return sample_to_response_; }
  std::uint64_t onsets() const { return onsets_; }
  std::uint64_t timeouts() const { return timeouts_; }

 private:
  struct Joint {
    bool has_anchor = false;
    double anchor_rad = 0.0;
    TimeNs still_since_ns = 0;
    double last_command_rad = 0.0;
    TimeNs last_command_ns = 0;
    bool probing = false;
    bool confirmed = false;
    bool responded = false;
    bool crossed = false;
    TimeNs crossed_ns = 0;  // the command's crossing (issue time)
    TimeNs origin_ns = 0;   // the human sample behind that command
    TimeNs issued_ns = 0;   // the onset (band exit)
    TimeNs response_ns = 0;
    double baseline_rad = 0.0;
  };
  void finish(Joint& j);
  void reanchor(Joint& j);

  ResponseDetectorConfig config_;
  std::array<Joint, kJointCount> joints_{};
  bool has_encoder_ = false;
  JointVector latest_position_rad_{};
  LatencyRecorder command_to_response_;
  LatencyRecorder sample_to_response_;
  std::uint64_t onsets_ = 0;
  std::uint64_t timeouts_ = 0;
};

}  // namespace seedumi
