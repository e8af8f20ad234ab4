// The scripted operator's nominal demos through the real physics: each task's
// demo with every per-demo variation set to zero (no aim error, no timing
// jitter, the mean press / squeeze / pitch) must succeed by its detector, and
// a demo the operator gets plainly wrong must fail, so the detector is not
// passing demos that did not happen.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {
namespace {

// The task's spec with the operator's spreads zeroed: the nominal demo.
TaskSpec nominal(const char* task) {
  TaskSpec spec = load_task_spec(default_task_file(task));
  for (auto& [name, value] : spec.operator_params) {
    if (name.find("_sd") != std::string::npos || name == "timing_jitter") value = 0.0;
  }
  return spec;
}

TaskVerdict run_demo(TaskSpec spec, std::uint64_t seed) {
  TaskEngine engine(std::move(spec), seed);
  while (!engine.done()) engine.tick();
  EXPECT_EQ(engine.instability_count(), 0);
  return engine.verdict();
}

TEST(SimTaskDemos, NominalWipeCoversTheRegion) {
  const TaskVerdict v = run_demo(nominal("wipe"), 1);
  EXPECT_EQ(v.outcome, TaskOutcome::Success) << v.reason;
  EXPECT_GE(v.metric, 0.85) << v.reason;
}

TEST(SimTaskDemos, WipeWithThePalmHoveringOverThePadFails) {
  TaskSpec spec = nominal("wipe");
  spec.operator_params["press_mean_m"] = -0.008;  // the palm stops 8 mm above the pad
  const TaskVerdict v = run_demo(std::move(spec), 1);
  EXPECT_EQ(v.outcome, TaskOutcome::Failure) << v.reason;
  EXPECT_LT(v.metric, 0.1) << v.reason;
}

TEST(SimTaskDemos, NominalBallLandsInTheBasket) {
  const TaskVerdict v = run_demo(nominal("ball"), 1);
  EXPECT_EQ(v.outcome, TaskOutcome::Success) << v.reason;
}

TEST(SimTaskDemos, BallGraspedAtThinAirStaysOnItsTee) {
  TaskSpec spec = nominal("ball");
  spec.palm_offset_m[2] += 0.04;  // the hand closes 40 mm above where it should
  const TaskVerdict v = run_demo(std::move(spec), 1);
  EXPECT_EQ(v.outcome, TaskOutcome::Failure) << v.reason;
}

// What the spray demo did to the button, traced from the sim state every tick
// (independently of the detector): the deepest press while a thumb geom
// touched the button, the shallowest (most pushed-out) button position, and
// the deepest any thumb geom sank into the can or the button.
struct SprayTrace {
  TaskVerdict verdict;
  double thumb_press_m = 0.0;
  double least_depth_m = 0.0;
  double thumb_penetration_m = 0.0;
};

SprayTrace run_spray(TaskSpec spec, std::uint64_t seed) {
  TaskEngine engine(std::move(spec), seed);
  const mjModel& m = engine.model();
  const int button = mj_name2id(&m, mjOBJ_GEOM, "spray_button");
  const int can = mj_name2id(&m, mjOBJ_GEOM, "spray_can");
  const int depth_at = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "spray_actuator")];
  const auto is_thumb = [&](int geom) {
    const char* name = mj_id2name(&m, mjOBJ_GEOM, geom);
    return name && std::string(name).rfind("thumb", 0) == 0;
  };
  SprayTrace t;
  while (!engine.done()) {
    engine.tick();
    const mjData& d = engine.data();
    const double depth = d.qpos[depth_at];
    t.least_depth_m = std::min(t.least_depth_m, depth);
    for (int i = 0; i < d.ncon; ++i) {
      const mjContact& c = d.contact[i];
      const int object = c.geom1 == button || c.geom1 == can ? c.geom1 : c.geom2;
      const int other = object == c.geom1 ? c.geom2 : c.geom1;
      if ((object != button && object != can) || !is_thumb(other)) continue;
      t.thumb_penetration_m = std::max(t.thumb_penetration_m, -c.dist);
      if (object == button) t.thumb_press_m = std::max(t.thumb_press_m, depth);
    }
  }
  EXPECT_EQ(engine.instability_count(), 0);
  t.verdict = engine.verdict();
  return t;
}

TEST(SimTaskDemos, NominalSprayThumbPushesTheButtonPastThePressDepthWhileGrasped) {
  const TaskSpec spec = nominal("spray");
  const double press_depth_m = spec.success("press_depth_m");
  const SprayTrace t = run_spray(spec, 1);
  EXPECT_EQ(t.verdict.outcome, TaskOutcome::Success) << t.verdict.reason;
  EXPECT_GE(t.verdict.metric, press_depth_m) << t.verdict.reason;  // deepest while grasped
  EXPECT_GE(t.thumb_press_m, press_depth_m);  // and it was the thumb on the button
  // The thumb loads the button's face: it neither tunnels into the can or the
  // button (the soft contacts let it sink 20-28 mm) nor pushes the button out
  // from behind (it went to -10 mm).
  EXPECT_LT(t.thumb_penetration_m, 0.002);
  EXPECT_GT(t.least_depth_m, -0.002);
}

TEST(SimTaskDemos, SprayWithAWeakThumbPressFails) {
  TaskSpec spec = nominal("spray");
  spec.operator_params["press_mean"] = 0.0;  // the thumb only rests on the button
  const double press_depth_m = spec.success("press_depth_m");
  const SprayTrace t = run_spray(std::move(spec), 1);
  EXPECT_EQ(t.verdict.outcome, TaskOutcome::Failure) << t.verdict.reason;
  EXPECT_LT(t.verdict.metric, press_depth_m) << t.verdict.reason;
  EXPECT_GT(t.thumb_press_m, 0.0);  // the thumb was on the button, just not pressing it home
}

}  // namespace
}  // namespace seedumi
