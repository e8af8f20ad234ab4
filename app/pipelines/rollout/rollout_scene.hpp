#pragma once
// Where a rollout runs, behind one small interface so the rollout loop is the
// same for both:
// - the default robot scene (resources/sim/scene.xml): the sim robot hand
//   alone, its wrist fixed at the origin, no task objects, no detector;
// - a task scene (drivers/sim/tasks): RigEngine on the task file with
//   RobotDrive::External. The robot hand lives in its own copy of the task
//   scene, started from the randomised start of demo `episode_index` of the
//   run's seed (the start collect gives its episode `episode_index`), with the
//   arm and hand at the scripted operator's starting wrist. The hand takes the
//   checked command after the servo delay, the arm follows the wrist target
//   with its lag, and the task's detector judges the robot's scene. (The
//   scripted operator keeps running in the rig's other copy of the scene; no
//   one records or looks at it.)
#include <cstdint>
#include <memory>
#include <optional>

#include "core/export/resample.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {

class RolloutScene {
 public:
  virtual ~RolloutScene() = default;
  // What the fisheye renders (the hand's own copy of its scene).
  virtual const mjModel& model() const = 0;
  virtual const mjData& data() const = 0;
  // One 1 ms step holding the hand where it is: the reading before the first command.
  virtual const RobotStep& rest() = 0;
  // One 1 ms step: the hand's checked command; the arm's target (nullopt: keep the last one;
  // the default scene has no arm and ignores it).
  virtual const RobotStep& step(const JointVector& command_rad,
                                const std::optional<Pose>& wrist_target) = 0;
  // The arm's flange pose now: the observation's wrist and the recorded wrist_pose stream.
  virtual Pose wrist() const = 0;
  // The task detector's verdict on the robot's scene now; nullopt without a task.
  virtual std::optional<TaskVerdict> verdict() const = 0;
  // Task scenes: the demo's seed and randomised start (0 and empty on the default scene).
  virtual std::uint64_t task_seed() const = 0;
  virtual std::vector<TaskStartPose> start_poses() const = 0;
  // Times the robot's simulation went unstable and was reset (MuJoCo warnings): a rollout with
  // any is a simulation failure as much as the policy's.
  virtual int instability_count() const = 0;
};

std::unique_ptr<RolloutScene> make_default_rollout_scene();
// ConfigError naming the task file when it is not a sim task rig config.
std::unique_ptr<RolloutScene> make_task_rollout_scene(const TaskSpec& spec, std::uint64_t run_seed,
                                                      std::uint64_t episode_index);

}  // namespace seedumi
