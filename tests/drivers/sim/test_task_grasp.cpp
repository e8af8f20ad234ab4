// A task file's own grasp posture: parsed and validated, and turned into
// pre-shape and closed targets by the calibration grasps' rules; without one
// the task keeps its grasp type's calibration postures exactly.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.hpp"
#include "drivers/sim/tasks/task_grasp.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi {
namespace {

std::string task_json(const std::string& grasp_extra) {
  return R"({"rig": "sim", "scene": "../task-ball.xml", "task": {"name": "ball", "kind": "ball",
      "catalog_task": "ball_throwing", "grasp": {"body": "ball", "type": "spherical")" +
         grasp_extra + "}}}";
}

std::string numbers(double first, double rest) {
  std::string s = "[" + std::to_string(first);
  for (int i = 1; i < 20; ++i) s += ", " + std::to_string(rest);
  return s + "]";
}

TEST(SimTasks, WithoutItsOwnPostureATaskKeepsTheCalibrationGrasp) {
  const TaskSpec spec = parse_task_spec(task_json(""), "ball.json");
  const TaskGrasp g = task_grasp(spec);
  EXPECT_EQ(task_preshape(g), preshape_posture(GraspType::Spherical));
  EXPECT_EQ(task_closed(g, 0.7), closed_posture(GraspType::Spherical, 0.7));
  EXPECT_EQ(task_closed(g, 0.0), contact_posture(GraspType::Spherical));
}

TEST(SimTasks, ATaskPostureClosesAlongItsOwnClosure) {
  // Thumb cmc_flex closes by 0.2 rad per squeeze; every other joint by 0.01 (too little to join).
  const TaskSpec spec =
      parse_task_spec(task_json(R"(, "contact_posture_rad": )" + numbers(0.1, 0.3) +
                                R"(, "closure_rad": )" + numbers(0.2, 0.01)),
                      "ball.json");
  const TaskGrasp g = task_grasp(spec);
  EXPECT_FALSE(g.calibration);
  EXPECT_TRUE(g.fingers_used[0]);
  EXPECT_FALSE(g.fingers_used[1]);
  EXPECT_NEAR(task_closed(g, 0.5)[0], 0.1 + 0.5 * 0.2, 1e-12);
  EXPECT_NEAR(task_closed(g, 0.5)[5], 0.3 + 0.5 * 0.01, 1e-12);
  // Pre-shape: the thumb backs off 1.2 closures, unused fingers stay where they are.
  EXPECT_NEAR(task_preshape(g)[0], 0.1 - 1.2 * 0.2, 1e-12);
  EXPECT_NEAR(task_preshape(g)[4], 0.3, 1e-12);
}

TEST(SimTasks, ATaskPostureIsCheckedWhenTheFileIsRead) {
  EXPECT_THROW(parse_task_spec(task_json(R"(, "closure_rad": )" + numbers(0.1, 0.1)), "b.json"),
               ConfigError);  // a closure needs its contact posture
  EXPECT_THROW(parse_task_spec(task_json(R"(, "contact_posture_rad": [0.1, 0.2])"), "b.json"),
               ConfigError);  // 20 joints
  EXPECT_THROW(
      parse_task_spec(task_json(R"(, "contact_posture_rad": )" + numbers(9.0, 0.1)), "b.json"),
      ConfigError);  // beyond any joint's range
}

}  // namespace
}  // namespace seedumi
