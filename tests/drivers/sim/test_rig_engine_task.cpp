// The rig engine on a task scene (a task file as the rig config, what
// resources/rigs/sim-task-*.json name): the task's scripted operator drives it instead of the
// calibration schedule, the task status reports each demo's seed and randomised start, and
// restart_task() judges the demo in progress and draws the next one's start.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/rig_engine.hpp"
#include "drivers/sim/tasks/task_engine.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

using namespace seedumi;

namespace {

SimRigConfig task_rig(const char* task, std::uint64_t seed) {
  SimRigConfig c = load_sim_rig_config(default_task_file(task));
  c.seed = seed;
  return c;
}

void expect_same_start(const std::vector<TaskStartPose>& got,
                       const std::vector<TaskStartPose>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].body, want[i].body);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(got[i].position_m[k], want[i].position_m[k]);
    EXPECT_EQ(got[i].yaw_rad, want[i].yaw_rad);
  }
}

bool same_start(const std::vector<TaskStartPose>& a, const std::vector<TaskStartPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position_m != b[i].position_m || a[i].yaw_rad != b[i].yaw_rad) return false;
  return true;
}

}  // namespace

TEST(RigEngineTask, ATaskRigRunsTheTaskOperatorNotTheCalibrationSchedule) {
  const SimRigConfig config = task_rig("ball", 7);
  ASSERT_TRUE(config.task_file);
  const TaskSpec spec = load_task_spec(*config.task_file);
  RigEngine engine(config);
  // The task engine the rig should be running: same spec, the first demo's seed.
  TaskEngine reference(spec, task_episode_seed(7, 0), config.human_exo_seed);
  const std::uint64_t activities = engine.activity_count();
  double moved_rad = 0.0;
  JointVector first{};
  for (int i = 0; i < 400; ++i) {
    const RigTickOutput& out = engine.tick();
    const TaskTickOutput& want = reference.tick();
    if (i == 0) first = out.human.angle_rad;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ASSERT_EQ(out.human.angle_rad[j], want.human.angle_rad[j]) << "tick " << i << " joint " << j;
      moved_rad = std::max(moved_rad, std::abs(out.human.angle_rad[j] - first[j]));
    }
  }
  EXPECT_GT(moved_rad, 0.0);  // the comparison above is of an operator that moves
  EXPECT_EQ(engine.activity_count(), activities) << "the calibration schedule advanced";
  EXPECT_EQ(engine.task_status().task, "ball");
  EXPECT_NEAR(engine.task_status().elapsed_s, 0.4, 1e-9);
  EXPECT_FALSE(engine.task_status().done);
}

TEST(RigEngineTask, TheStatusReportsTheSeedAndTheStartPosesOfTheDemo) {
  for (const char* task : {"spray", "ball", "wipe"}) {
    SCOPED_TRACE(task);
    const SimRigConfig config = task_rig(task, 11);
    const TaskSpec spec = load_task_spec(*config.task_file);
    RigEngine engine(config);
    const LiveTaskStatus& s = engine.task_status();
    EXPECT_EQ(s.task, spec.name);
    EXPECT_EQ(s.episode, 1u);
    EXPECT_EQ(s.seed, task_episode_seed(11, 0));
    EXPECT_EQ(s.duration_s, spec.duration_s);
    ASSERT_EQ(s.start.size(), spec.randomise.size());
    expect_same_start(s.start, TaskEngine(spec, s.seed, config.human_exo_seed).start_poses());
    for (std::size_t i = 0; i < s.start.size(); ++i) {
      const BodyRange& r = spec.randomise[i];
      EXPECT_EQ(s.start[i].body, r.body);
      for (std::size_t k = 0; k < 2; ++k)
        EXPECT_LE(std::abs(s.start[i].position_m[k] - r.center_m[k]), r.half_range_m[k] + 1e-12);
      EXPECT_LE(std::abs(s.start[i].yaw_rad), r.yaw_half_range_rad + 1e-12);
    }
    // Another rig seed, another start: the status is not a constant.
    RigEngine other(task_rig(task, 12));
    EXPECT_NE(other.task_status().seed, s.seed);
  }
}

TEST(RigEngineTask, RestartJudgesTheDemoInProgressAndDrawsTheNextStart) {
  const SimRigConfig config = task_rig("spray", 3);
  const TaskSpec spec = load_task_spec(*config.task_file);
  RigEngine engine(config);
  for (int i = 0; i < 200; ++i) engine.tick();
  const std::vector<TaskStartPose> first = engine.task_status().start;
  EXPECT_FALSE(engine.task_status().verdict);

  engine.restart_task();
  const LiveTaskStatus& s = engine.task_status();
  EXPECT_EQ(s.episode, 2u);
  EXPECT_EQ(s.seed, task_episode_seed(3, 1));
  EXPECT_EQ(s.elapsed_s, 0.0);
  EXPECT_FALSE(s.done);
  expect_same_start(s.start, TaskEngine(spec, s.seed, config.human_exo_seed).start_poses());
  EXPECT_FALSE(same_start(s.start, first)) << "the next demo starts where the last one did";
  // The demo cut short is judged as far as it got (0.2 s in: the can was never pressed).
  ASSERT_TRUE(s.verdict);
  EXPECT_EQ(s.verdict_episode, 1u);
  EXPECT_EQ(s.verdict->outcome, TaskOutcome::Failure);

  // The rig goes on with demo 2: its operator is the one that seed draws.
  TaskEngine reference(spec, s.seed, config.human_exo_seed);
  for (int i = 0; i < 100; ++i) {
    const RigTickOutput& out = engine.tick();
    const TaskTickOutput& want = reference.tick();
    ASSERT_EQ(out.human.angle_rad, want.human.angle_rad) << "tick " << i;
  }
}
