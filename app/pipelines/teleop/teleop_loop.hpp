#pragma once
// The teleoperation loop (condition T, docs/TELEOP.md): the operator's exoskeleton samples ->
// history features -> the learned mapping -> CommandGuard (limits, bounded step, watchdog) ->
// the robot hand, and the operator's wrist pose -> the arm's target. Written against the device
// interfaces (a HandPort, a RobotArm, samples pushed in from any EncoderSource / PoseSource
// sink), so the simulated and the real rig run the same code.
//
// Threads: the on_* inputs, estop(), request_resume() and stats() may be called from any thread
// (driver threads, the GUI); start(), step() and finish() from the one loop thread
// (TeleopRunner, or a test). Time for the guard is passed in; latency stamps come from the
// injected clock (monotonic_now_ns by default) so tests can fake both.
//
// Safety rules:
//  - every command goes through the guard; a guard fault stops the loop (GuardStopped);
//  - no human sample for longer than human_stream_timeout_ns: HumanStreamLost, the robot holds
//    its last commanded position (the guard repeats it), and nothing resumes by itself, fresh
//    samples or not, until request_resume() while the stream is fresh;
//  - estop() disables the hand at once (GuardedHand::estop) and ends the loop for good.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/safety/guarded_hand.hpp"
#include "core/stream/sample_sink.hpp"
#include "core/teleop/response_detector.hpp"
#include "core/teleop/teleop_stats.hpp"
#include "drivers/interfaces/device.hpp"

namespace seedumi {

// What the loop does with the wrist pose.
enum class ArmFollow : std::uint8_t { WristPose = 0, Off };

struct TeleopOptions {
  // One command per human sample (1 kHz exoskeleton), checked at the hand's 1 kHz.
  CommandGuardConfig guard = teleop_guard_config();
  TimeNs human_stream_timeout_ns = 50 * kNsPerMs;
  ArmFollow arm = ArmFollow::WristPose;
  ResponseDetectorConfig response;
  static CommandGuardConfig teleop_guard_config();
  void validate() const;  // ConfigError naming the field
};

using TeleopClock = std::function<TimeNs()>;

class TeleopLoop {
 public:
  // The mapper, the hand and the arm (may be null) must outlive the loop. ConfigError for bad
  // options.
  TeleopLoop(TeleopMapper& mapper, HandPort& hand, RobotArm* arm, TeleopOptions options = {},
             TeleopClock clock = monotonic_now_ns);
  TeleopLoop(const TeleopLoop&) = delete;
  TeleopLoop& operator=(const TeleopLoop&) = delete;

  // Inputs, from any thread; cheap (a copy into an inbox).
  void on_human(const EncoderSample& sample);
  void on_robot(const EncoderSample& sample);  // the robot-worn unit (counted)
  // The hand's measured joint positions: the response the latency measurement looks for.
  void on_robot_state(const JointStateSample& sample);
  void on_pose(const PoseSample& sample);

  // Arms the guard from the hand's measured position (the hand's target is set there before it
  // is enabled) and starts Running. NoJointState: try again once the hand reports.
  ArmResult start(TimeNs now_ns);
  // One pass: the inbox, the mapping, the watchdog, one guard tick, the arm target.
  TeleopState step(TimeNs now_ns);
  // Waits until a human sample is queued or timeout; true when one is.
  bool wait_for_human(TimeNs timeout_ns);
  // Stops the loop (Finished); the hand keeps its last checked command.
  void finish(const std::string& reason);

  // Any thread. Disables the hand now; the loop is EStopped from the next step on.
  void estop();
  // Any thread. Asks to leave HumanStreamLost: the operator's explicit resume. The next step
  // resumes only if a human sample arrived within the timeout; else the request is dropped and
  // counted (resume_refusals()).
  void request_resume();

  TeleopState state() const { return state_.load(); }
  TeleopStats stats() const;
  GuardStatus guard_status() const { return guarded_.status(); }
  std::uint64_t resume_refusals() const { return resume_refusals_.load(); }
  const TeleopOptions& options() const { return options_; }

 private:
  void leave_running(TeleopState next, std::string reason);
  // The phases of one step, in order.
  std::optional<PoseSample> drain_inbox();
  void honour_resume(TimeNs now_ns);
  void map_human_samples(TimeNs now_ns);
  void watch_human_stream(TimeNs now_ns);
  void tick_guard(TimeNs now_ns);
  // Latency summaries scan the histograms: at most every kSummaryEveryNs on the hot path.
  enum class PublishLatency : std::uint8_t { WhenDue = 0, Now };
  static constexpr TimeNs kSummaryEveryNs = 100 * kNsPerMs;
  void publish_stats(PublishLatency latency);

  TeleopMapper& mapper_;
  RobotArm* arm_;
  TeleopOptions options_;
  TeleopClock clock_;
  GuardedHand guarded_;
  ResponseDetector detector_;

  std::atomic<TeleopState> state_{TeleopState::Idle};
  std::atomic<bool> estop_requested_{false};
  std::atomic<bool> resume_requested_{false};
  std::atomic<std::uint64_t> resume_refusals_{0};

  // Inbox (input threads -> loop thread).
  std::mutex inbox_mutex_;
  std::condition_variable inbox_cv_;
  std::vector<EncoderSample> human_in_;
  std::vector<EncoderSample> robot_in_;
  std::vector<JointStateSample> state_in_;
  std::optional<PoseSample> pose_in_;
  std::uint64_t human_received_ = 0;
  std::uint64_t robot_received_ = 0;

  // Loop thread only.
  std::vector<EncoderSample> human_batch_;
  std::vector<EncoderSample> robot_batch_;
  std::vector<JointStateSample> state_batch_;
  bool has_tick_ = false;
  TimeNs last_tick_ns_ = 0;
  TimeNs last_human_ns_ = 0;  // host stamp of the newest human sample (or the start time)
  TimeNs last_mapped_t_ns_ = 0;
  bool has_mapped_t_ = false;
  TimeNs origin_ns_ = 0;  // host stamp of the sample behind the newest submitted command
  bool fresh_command_ = false;
  TimeNs fresh_inference_ns_ = 0;
  LatencyRecorder sample_to_command_;
  LatencyRecorder inference_;
  LatencyRecorder studio_added_;
  TeleopStats work_;
  bool has_summary_ = false;
  TimeNs last_summary_ns_ = 0;

  mutable std::mutex stats_mutex_;
  TeleopStats published_;
};

}  // namespace seedumi
