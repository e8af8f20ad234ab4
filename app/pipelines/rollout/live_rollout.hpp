#pragma once
// One policy rollout on a running rig (issue 13: "real robot: the operator
// resets the scene, presses start, labels"), over the driver interfaces only:
// the robot-side EncoderSource's samples and the Camera's frames reach the
// rollout through RolloutTap (the rig's sink, which passes everything on to
// the hub the recorder reads), the RobotArm's pose is polled, the RobotHand is
// commanded only through a GuardedHand (core/safety), and the action's wrist
// part goes to RobotArm::set_pose_target. The real Wuji hand / RealMan arm /
// UVC camera drivers and the sim rig (robot_drive external, as `seedumi
// teleop` sets it) implement the same interfaces.
//
// As sim_rollout does: the observation is built by LiveObservation (the
// export's sample contract) at t0 + k / fps, inference runs on the
// PolicyExecutor's thread, its chunks are executed (temporal ensemble or
// receding horizon), interpolated to the hand's 1 kHz on the wall clock and
// passed through the guard; a late chunk holds the hand, never extrapolates.
// Times are the monotonic host clock (each sample's host stamp).
//
// Ends: the duration, the operator's stop (counts: the operator labels it),
// the policy stopping (the server went away: its reason), a guard fault, the
// e-stop (the hand is disabled at once) or the cancel token (a pause: does
// not count). The episode is a `rollout` episode with the header a sim
// rollout has (rollout_policy, rollout_seed, rollout_scene), the chunk timing
// as events; no detector: the success label is the operator's.
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/recorder/recording_controller.hpp"
#include "drivers/interfaces/device.hpp"

namespace seedumi {

// The rig's sink during live rollouts: passes every sample on (to the hub the recorder and the
// views read) and, while collecting, keeps the robot-side encoders and the camera's frames for
// the rollout's control thread.
class RolloutTap final : public SampleSink {
 public:
  explicit RolloutTap(SampleSink* downstream) : downstream_(downstream) {}
  void on_encoders(EncoderSide side, const EncoderSample& sample) override;
  void on_command(const JointCommandSample& sample) override;
  void on_joint_state(const JointStateSample& sample) override;
  void on_pose(const PoseSample& sample) override;
  void on_frame(const FrameSample& sample) override;
  void on_event(const EventSample& sample) override;

  struct Inputs {
    std::vector<EncoderSample> encoders;
    std::vector<FrameSample> frames;
  };
  void set_collecting(bool on);
  Inputs take();  // what arrived since the last call

 private:
  SampleSink* downstream_;
  std::atomic<bool> collecting_{false};
  std::mutex mutex_;
  Inputs inbox_;
};

// What a live rollout drives and reads. The recording's hub must be downstream of the tap.
struct LiveRolloutRig {
  RobotHand& hand;
  RobotArm* arm = nullptr;  // null: the wrist part of the action goes nowhere
  RolloutTap& tap;
  RecordingController& recording;
  Catalog& catalog;
  std::string rig_name;
};

// Set from any thread (the operator's keys, the studio's buttons) while a rollout runs.
struct LiveRolloutControl {
  CancelToken cancel;                        // Ctrl-C, the job's cancel: ends as Cancelled
  const std::atomic<bool>* pause = nullptr;  // the operator's pause: ends as Cancelled
  const std::atomic<bool>* stop = nullptr;   // the operator's stop: ends as OperatorStopped
  const std::atomic<bool>* estop = nullptr;  // disables the hand at once
};

// Runs one rollout of `policy` (reset first) for options.duration_s on the wall clock and files
// it. ConfigError when the action width does not fit the sample options; IoError when the
// episode cannot be closed. A rig whose streams do not start (3 s), or a guard that will not
// arm, is an Error naming what is missing, before anything is recorded.
RolloutEpisode run_live_rollout(LiveRolloutRig& rig, Policy& policy, const RolloutOptions& options,
                                const LiveRolloutControl& control);

}  // namespace seedumi
