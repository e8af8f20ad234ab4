#pragma once
// The live side of the teleoperation loop: TeleopTap is the SampleSink a rig delivers into (it
// feeds the loop and passes every sample on, e.g. to the StreamHub the recorder and the views
// read), and TeleopRunner is the loop's thread: it wakes on each human sample (or every
// `idle_wake_ns` without one, so the watchdog and the guard keep ticking), steps the loop on
// the monotonic clock and ends at an e-stop, a finish or stop().
#include <atomic>
#include <string>
#include <thread>

#include "app/pipelines/teleop/teleop_loop.hpp"

namespace seedumi {

// Which human samples the tap gives the loop: the rig's own, or none (a test or bench feeds
// the loop itself, the rig's robot side still going to it).
enum class HumanInput : std::uint8_t { FromRig = 0, External };

class TeleopTap final : public SampleSink {
 public:
  // `downstream` may be null (nothing passed on); it must outlive the tap. The rig is usually
  // built with the tap as its sink before the loop exists (the loop needs the rig's hand):
  // attach() the loop then; until then samples only pass on.
  explicit TeleopTap(SampleSink* downstream, HumanInput human = HumanInput::FromRig);
  void attach(TeleopLoop* loop) { loop_.store(loop); }  // null detaches; the loop must outlive it
  void on_encoders(EncoderSide side, const EncoderSample& sample) override;
  void on_command(const JointCommandSample& sample) override;
  void on_joint_state(const JointStateSample& sample) override;
  void on_pose(const PoseSample& sample) override;
  void on_frame(const FrameSample& sample) override;
  void on_event(const EventSample& sample) override;

 private:
  std::atomic<TeleopLoop*> loop_{nullptr};
  SampleSink* downstream_;
  HumanInput human_;
};

struct TeleopRunnerOptions {
  TimeNs idle_wake_ns = kNsPerMs;            // guard and watchdog cadence without samples
  TimeNs arm_timeout_ns = 2 * kNsPerSecond;  // waiting for the hand's first joint state
};

class TeleopRunner {
 public:
  explicit TeleopRunner(TeleopLoop& loop, TeleopRunnerOptions options = {});
  ~TeleopRunner();  // stop()
  TeleopRunner(const TeleopRunner&) = delete;
  TeleopRunner& operator=(const TeleopRunner&) = delete;

  // Arms the loop (waiting up to arm_timeout_ns for the hand to report) and starts the thread.
  // Error naming the guard's answer when it cannot arm.
  void start();
  // Finishes the loop (unless it already stopped) and joins the thread; idempotent.
  void stop(const std::string& reason = "stopped by the operator");
  bool running() const { return running_.load(); }

 private:
  void run();
  TeleopLoop& loop_;
  TeleopRunnerOptions options_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace seedumi
