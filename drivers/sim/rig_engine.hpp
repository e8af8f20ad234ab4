#pragma once
// One tick (1 ms) of the whole simulated rig, with no threads and no clock:
// the virtual operator works through the schedule (a grasp per object, free
// gestures) with the human hand and its exoskeleton unit; the robot hand,
// wearing the other unit, either mirrors the operator through the ideal
// free-space mapping (teleoperation) or follows external commands; the
// T265 reports the operator's wrist at 200 Hz; the arm follows its pose
// target with lag and carries the robot hand. SimRig paces this in real time;
// the benchmark and tests call tick() as fast as they like.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>

#include "core/safety/command_guard.hpp"
#include "core/samples/samples.hpp"
#include "core/stream/sample_sink.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_rig_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/tasks/task_engine.hpp"
#include "drivers/sim/wrist.hpp"

namespace seedumi {

struct RigTickOutput {
  TimeNs device_ns = 0;  // the rig's own clock: tick x 1 ms
  EncoderSample human;
  EncoderSample robot;
  JointCommandSample command;
  JointStateSample state;
  bool has_pose = false;
  PoseSample pose;
  // Task scenes: the scripted operator's action that began on this tick.
  std::optional<std::string> phase_label;
};

// What a renderer needs to draw one hand in its own copy of the scene.
struct SceneSnapshot {
  TimeNs device_ns = 0;
  SimObject object = SimObject::FreeSpace;
  JointVector position_rad{};
  MountPose mount;
  // Task scenes only: the whole scene state of this side's simulation (free
  // bodies included), so the camera shows the task objects where they are.
  std::vector<double> qpos;
  std::vector<double> mocap_pos;
  std::vector<double> mocap_quat;
};

// The live rig on a task scene (SimRigConfig::task_file): which demo of the
// task is running, from which randomised start, and how the last one ended.
struct LiveTaskStatus {
  std::string task;           // the task's name; empty: the rig runs its calibration schedule
  std::uint64_t episode = 0;  // task demos begun on this rig (1 = the first)
  std::uint64_t seed = 0;     // of the demo in progress: task_episode_seed(rig seed, episode - 1)
  std::vector<TaskStartPose> start;
  double duration_s = 0.0;  // the scripted demo's length
  double elapsed_s = 0.0;   // into the demo in progress
  bool done = false;        // the script ended; the next demo starts after a short rest
  // The detector's verdict of the demo in progress once done, else of the previous one; judged
  // on the side that is recorded: the operator's simulation when the robot mirrors the operator,
  // the robot's when the robot is driven externally (teleoperation).
  std::optional<TaskVerdict> verdict;
  std::uint64_t verdict_episode = 0;  // which demo `verdict` belongs to
};

// The seed of demo `index` (0-based) of a live task rig with `seed`: the same
// as `seedumi collect --seed` gives its episode `index`, so a live demo can be
// matched with a collected one.
std::uint64_t task_episode_seed(std::uint64_t seed, std::uint64_t index);

// |e_r - e_h| over the activity's closing joints while the operator's hand
// is quasi-static (every closing joint slower than 0.15 rad/s), split by
// ground-truth contact (either hand touching the object), per object.
struct LiveDiscrepancy {
  struct Tally {
    double free_sum_rad = 0.0;
    std::uint64_t free_ticks = 0;
    double contact_sum_rad = 0.0;
    std::uint64_t contact_ticks = 0;
  };
  std::map<SimObject, Tally> per_object;  // objects seen so far
  double free_mean(SimObject o) const;
  double contact_mean(SimObject o) const;
  std::uint64_t free_ticks(SimObject o) const;
  std::uint64_t contact_ticks(SimObject o) const;
};

class RigEngine {
 public:
  // `task`: a task spec already loaded (and perhaps adjusted, e.g. a shorter demo) instead of
  // config.task_file's; config.task_file becomes task->file.
  explicit RigEngine(SimRigConfig config, std::optional<TaskSpec> task = std::nullopt);

  const RigTickOutput& tick();
  std::uint64_t ticks() const { return ticks_; }
  TimeNs time_ns() const { return static_cast<TimeNs>(ticks_) * kNsPerMs; }

  // External drive (RobotDrive::External): hand targets and arm pose target.
  void set_hand_targets(const JointVector& position_rad);
  void set_arm_target(const WristPose& pose);
  void set_robot_servo_mode(HandSim::ServoMode mode);

  SimObject current_object() const { return schedule_[activity_index_].object; }
  MotionPhase current_phase() const { return phase_; }
  const RigActivity& current_activity() const { return schedule_[activity_index_]; }
  std::uint64_t activity_count() const { return activity_count_; }  // activities begun so far
  SceneSnapshot snapshot(EncoderSide side) const;
  const WristPose& human_wrist() const { return wrist_true_; }
  const WristPose& arm_pose() const { return arm_.pose(); }
  const LiveDiscrepancy& live_discrepancy() const { return live_; }
  std::uint32_t robot_joints_at_effort_limit() const;
  int instability_count() const;

  const SimRigConfig& config() const { return config_; }
  // Task scenes: the demo in progress and the last verdict; restart_task() begins the next demo
  // now (the studio does this when an episode starts). No-ops without a task.
  const LiveTaskStatus& task_status() const { return task_status_; }
  void restart_task();
  // Policy rollouts (RobotDrive::External): begins demo `index` (0-based: seed
  // task_episode_seed(seed, index), as collect's episode `index`) now, with the robot's arm and
  // hand at the operator's starting wrist, so a rollout starts where that demo did.
  void begin_task_episode(std::uint64_t index);
  // The scripted operator of the demo in progress (its draws, detector name); null without a task.
  const TaskEngine* task_engine() const { return task_.get(); }
  // The robot side's detector on the demo in progress, as far as it got (task_status() files the
  // same detector's verdict at the end when the robot is driven externally); nullopt without a
  // task.
  std::optional<TaskVerdict> robot_task_verdict() const;
  GuardStatus mirror_guard_status() const { return mirror_guard_.status(); }
  SimHuman& human() { return *human_; }
  SimRobot& robot() { return *robot_; }
  const SimRobot& robot() const { return *robot_; }

 private:
  void begin_activity(std::size_t index);
  void update_wrist(double t_in_activity_s);
  JointVector human_target(double t_in_activity_s);
  JointVector guarded_mirror_command(const JointVector& mapped_rad);
  // This tick's robot hand command and arm target: the human encoders through the ideal mapping
  // after the mirror latency, or the external targets after the servo delay.
  JointVector robot_command(const JointVector& human_encoder_rad);
  const RigTickOutput& tick_task();
  void start_task_demo();
  void finish_task_demo();

  SimRigConfig config_;
  std::vector<RigActivity> schedule_;
  std::unique_ptr<SimHuman> human_;
  std::unique_ptr<SimRobot> robot_;
  T265Model t265_;
  ArmFollower arm_;
  MotionPlan plan_;
  std::size_t activity_index_ = 0;
  std::uint64_t activity_count_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t activity_start_tick_ = 0;
  double transit_s_ = 0.8;
  JointVector transit_from_{};
  WristPose wrist_from_;
  WristPose wrist_true_;
  MotionPhase phase_ = MotionPhase::Rest;
  JointVector external_targets_{};
  WristPose external_arm_target_;
  std::deque<JointVector> mirror_pipeline_;
  // External targets wait here for the servo delay (SimLatencyParams).
  std::deque<JointVector> servo_pipeline_;
  // The built-in teleoperation commands the hand too, so it goes through a
  // command guard like every other source (core/safety).
  CommandGuard mirror_guard_;
  bool mirror_armed_ = false;
  JointVector mirror_last_sent_{};
  std::uint64_t pose_every_ticks_ = 5;
  std::uint32_t seq_ = 0;
  LiveDiscrepancy live_;
  RigTickOutput out_;
  // Task scenes (config_.task_file): the scripted operator and the robot side's detector.
  std::optional<TaskSpec> task_spec_;
  std::unique_ptr<TaskEngine> task_;
  std::unique_ptr<SuccessDetector> robot_detector_;
  std::uint64_t task_done_tick_ = 0;
  LiveTaskStatus task_status_;
};

}  // namespace seedumi
