#pragma once
// Plain types of the teleoperation loop that a view can show without seeing
// the pipeline (app/pipelines/teleop/): the loop's state, its latency figures
// and the guard's counters. docs/TELEOP.md says what each number measures.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/safety/command_guard.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

// Which mapping turns the operator's encoders into hand commands.
enum class TeleopMapping : std::uint8_t {
  Learned = 0,    // a catalog mapping (P- or P+), by uid: condition T of the paper
  SimIdealDebug,  // the simulator's ideal inverse of the robot's exo unit; debugging only
};
std::string_view teleop_mapping_name(TeleopMapping mapping);

enum class TeleopState : std::uint8_t {
  Idle = 0,         // not started
  Running,          // human samples -> mapping -> guard -> hand
  HumanStreamLost,  // no human sample for longer than the watchdog: the robot holds; needs resume()
  GuardStopped,     // the command guard latched a fault: nothing is sent
  EStopped,         // e-stop: the hand is disabled and the loop has stopped
  Finished,         // stopped by the caller
};
std::string_view teleop_state_name(TeleopState state);

// Percentiles of one latency, in milliseconds.
struct LatencySummary {
  std::uint64_t count = 0;
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

// A latency histogram: O(1) per sample, no allocation after construction, so
// the real-time loop can record every command. Buckets are 1 us wide below
// 1 ms, 10 us to 100 ms, 1 ms to 10 s (longer: the last bucket); percentiles
// are the bucket's upper edge (nearest rank), the maximum is exact. Not
// thread-safe: the loop owns one per figure and copies summaries out.
class LatencyRecorder {
 public:
  LatencyRecorder();
  void add(TimeNs latency_ns);  // negative values count as 0
  void clear();
  std::uint64_t count() const { return count_; }
  LatencySummary summary() const;

 private:
  static std::size_t bucket_of(TimeNs latency_ns);
  static TimeNs upper_edge_ns(std::size_t bucket);
  std::vector<std::uint64_t> buckets_;
  std::uint64_t count_ = 0;
  TimeNs max_ns_ = 0;
};

// What the loop has done; a snapshot, safe to copy to any thread.
struct TeleopStats {
  TeleopState state = TeleopState::Idle;
  TeleopMapping mapping = TeleopMapping::Learned;
  std::string mapping_uid;
  std::uint64_t human_samples = 0;     // human encoder samples received
  std::uint64_t robot_samples = 0;     // robot encoder samples received
  std::uint64_t mapped_commands = 0;   // mapping outputs submitted to the guard
  std::uint64_t unmapped_samples = 0;  // samples the mapping gave no command for (held)
  std::uint64_t commands_sent = 0;     // guard ticks that sent a command to the hand
  std::uint64_t arm_targets_sent = 0;  // wrist poses forwarded to the arm
  std::uint64_t stream_losses = 0;     // Running -> HumanStreamLost transitions
  std::uint64_t resumes = 0;           // operator resumes after a loss
  // Human sample received (its host stamp) -> the hand command it produced issued.
  LatencySummary sample_to_command;
  // Of that, the mapping's inference (history features + model) alone.
  LatencySummary inference;
  // sample_to_command less inference: what the studio itself adds (inbox, wake-up, guard).
  LatencySummary studio_added;
  // Command issued -> the first robot joint-encoder sample that reflects it (motion onsets,
  // core/teleop/response_detector.hpp).
  LatencySummary command_to_response;
  // Human sample -> robot response, the sum a teleoperator feels.
  LatencySummary sample_to_response;
  std::uint64_t response_onsets = 0;    // motion onsets the response detector opened
  std::uint64_t response_timeouts = 0;  // of those, dropped without a response
  GuardStatus guard;
  std::string stop_reason;  // in words, once the loop left Running
};

// One line for a status bar or the CLI: "running, learned p_plus-…: sample->command p50 0.08 ms
// p99 0.31 ms, command->response p50 7.2 ms p99 9.0 ms, 0 losses".
std::string format_teleop_stats(const TeleopStats& stats);

}  // namespace seedumi
