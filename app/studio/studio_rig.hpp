#pragma once
// The devices the studio opened, behind the hub they push into: the MuJoCo
// rig by default, the synthetic stand-in, or whatever a rig file names. On the
// sim the Session panel can rebuild it for a task scene and for teleoperation
// (the sim's robot then takes external commands from the TeleopRunner, which
// reads the rig through the TeleopTap every sample passes on its way to the hub).
#include <memory>
#include <optional>
#include <string>

#include "app/pipelines/rollout/live_rollout.hpp"
#include "app/pipelines/teleop/teleop_runner.hpp"
#include "app/studio/studio_options.hpp"
#include "core/stream/stream_hub.hpp"
#include "drivers/registry/live_rig.hpp"
#include "drivers/sim/sim_rig.hpp"
#include "widgets/fisheye_view.hpp"

namespace seedumi::studio {

// Who drives the robot hand of the rebuilt rig.
enum class StudioRobotDrive : std::uint8_t { RigDefault = 0, Teleoperation };

class StudioRig {
 public:
  explicit StudioRig(const std::string& rig_argument);  // ConfigError for a bad rig
  ~StudioRig();
  StudioRig(const StudioRig&) = delete;
  StudioRig& operator=(const StudioRig&) = delete;

  void start();
  void stop();
  StreamHub& hub() { return hub_; }
  const StreamHub& hub() const { return hub_; }
  const std::string& name() const { return rig_->name(); }  // recorded in each episode header
  // The camera's lens, for the fisheye view's undistortion, when the rig has a
  // camera that reports one (the sim fisheye); none for the synthetic stand-in.
  std::optional<FisheyeLens> fisheye_lens();

  // Whether the rig the studio was started on is the sim (tasks and the rebuild need it).
  bool is_sim() const { return sim_base_; }
  // Stops teleoperation and the rig and opens the sim on `sim_task` (empty: the rig the studio
  // was started on), its robot driven as asked; started again when it was running. ConfigError
  // (the old rig kept) when the task's rig file cannot be opened.
  void rebuild(const std::string& sim_task, StudioRobotDrive drive);
  SimRig* sim_rig();  // null off the sim
  // The name of the sim task the rig runs now (resources/sim/tasks/<name>.json); empty: none,
  // the calibration schedule, or no sim.
  std::string running_task();

  // Teleoperation through `mapper` over the rig's hand and arm (the rig must be rebuilt with
  // StudioRobotDrive::Teleoperation). Error when the loop cannot arm.
  void start_teleop(std::unique_ptr<TeleopMapper> mapper);
  // Stops the loop's thread and detaches it; the loop and its figures stay readable until the
  // rig is stopped or rebuilt (a driver thread may still be inside the tap until then).
  void stop_teleop();
  TeleopLoop* teleop() { return loop_.get(); }  // null when not teleoperating

  // Policy rollouts of operator-paced evaluation campaigns (StudioEvalBackend): the rig's
  // devices, the tap the rollout reads the robot side through (every sample passes it on its
  // way to the hub), and the e-stop flag the studio's e-stop sets while a rollout runs.
  Rig* devices() { return rig_->rig(); }
  bool has_camera() const { return rig_->has_camera(); }
  RolloutTap& rollout_tap() { return rollout_tap_; }
  std::atomic<bool>& rollout_estop() { return rollout_estop_; }
  // While an operator-paced campaign holds the hand (start to finish, prompts included) the
  // studio's e-stop disables the hand at once, not only when the run next looks at the flag.
  void set_rollout_holds_hand(bool holds) { rollout_holds_hand_.store(holds); }
  // The studio's e-stop for rollouts: sets the flag, and disables the hand when a campaign
  // holds it. Any thread (the drivers' disable() is thread-safe).
  void estop_rollout();
  const TeleopMapper* teleop_mapper() const { return mapper_.get(); }

 private:
  void release_teleop();
  StreamHub hub_;  // declared first: the rig pushes into it until it is gone
  RolloutTap rollout_tap_{&hub_};
  TeleopTap tap_{&rollout_tap_};
  std::atomic<bool> rollout_estop_{false};
  std::atomic<bool> rollout_holds_hand_{false};
  std::string base_argument_;
  bool sim_base_ = false;
  std::string base_task_;  // the task the rig file the studio was started on runs, if any
  bool started_ = false;
  std::unique_ptr<LiveRig> rig_;
  std::unique_ptr<TeleopMapper> mapper_;
  std::unique_ptr<TeleopLoop> loop_;
  std::unique_ptr<TeleopRunner> runner_;
};

}  // namespace seedumi::studio
