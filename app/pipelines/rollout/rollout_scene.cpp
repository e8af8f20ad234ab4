#include "app/pipelines/rollout/rollout_scene.hpp"

#include "core/errors.hpp"
#include "drivers/sim/rig_engine.hpp"

namespace seedumi {
namespace {

Pose pose_of(const WristPose& w) {
  return Pose{w.position_m, w.orientation_wxyz};
}

WristPose wrist_of(const Pose& p) {
  return WristPose{p.position_m, p.orientation_wxyz};
}

class DefaultScene final : public RolloutScene {
 public:
  const mjModel& model() const override { return robot_.hand().model(); }
  const mjData& data() const override { return robot_.hand().data(); }
  const RobotStep& rest() override { return robot_.step(robot_.last().position_rad); }
  const RobotStep& step(const JointVector& command_rad, const std::optional<Pose>&) override {
    return robot_.step(command_rad);
  }
  Pose wrist() const override { return Pose{}; }  // no arm: the wrist stays at the origin
  std::optional<TaskVerdict> verdict() const override { return std::nullopt; }
  std::uint64_t task_seed() const override { return 0; }
  std::vector<TaskStartPose> start_poses() const override { return {}; }
  int instability_count() const override { return robot_.hand().instability_count(); }

 private:
  SimRobot robot_;
};

class TaskScene final : public RolloutScene {
 public:
  explicit TaskScene(SimRigConfig config, std::uint64_t episode_index)
      : engine_(std::move(config)) {
    engine_.begin_task_episode(episode_index);
  }
  const mjModel& model() const override { return engine_.robot().hand().model(); }
  const mjData& data() const override { return engine_.robot().hand().data(); }
  const RobotStep& rest() override {
    engine_.set_hand_targets(engine_.robot().hand().positions());
    engine_.tick();
    return engine_.robot().last();
  }
  const RobotStep& step(const JointVector& command_rad,
                        const std::optional<Pose>& wrist_target) override {
    engine_.set_hand_targets(command_rad);
    if (wrist_target) engine_.set_arm_target(wrist_of(*wrist_target));
    engine_.tick();
    return engine_.robot().last();
  }
  Pose wrist() const override { return pose_of(engine_.arm_pose()); }
  std::optional<TaskVerdict> verdict() const override { return engine_.robot_task_verdict(); }
  std::uint64_t task_seed() const override { return engine_.task_status().seed; }
  std::vector<TaskStartPose> start_poses() const override { return engine_.task_status().start; }
  int instability_count() const override { return engine_.robot().hand().instability_count(); }

 private:
  RigEngine engine_;
};

}  // namespace

std::unique_ptr<RolloutScene> make_default_rollout_scene() {
  return std::make_unique<DefaultScene>();
}

std::unique_ptr<RolloutScene> make_task_rollout_scene(const TaskSpec& spec, std::uint64_t run_seed,
                                                      std::uint64_t episode_index) {
  SimRigConfig config = load_sim_rig_config(spec.file);
  if (!config.task_file)
    throw ConfigError(spec.file.string() + ": not a sim task file (no \"task\" key)");
  config.seed = run_seed;
  config.drive = RobotDrive::External;
  return std::make_unique<TaskScene>(std::move(config), episode_index);
}

}  // namespace seedumi
