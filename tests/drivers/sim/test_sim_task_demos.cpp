// The scripted operator's nominal demos through the real physics: each task's
// demo with every per-demo variation set to zero (no aim error, no timing
// jitter, the mean press / squeeze / pitch) must succeed by its detector, and
// a demo the operator gets plainly wrong must fail, so the detector is not
// passing demos that did not happen.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace seedumi
