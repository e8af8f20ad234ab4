// The ball and the table of the ball task scene. Traced (issue 12/13): a ball
// that bounced off the basket's rim rolled on (no rolling resistance under
// condim 4) across the table and off its edge, then fell without end, since
// nothing was under the table ("-263381 mm up"); it was never pushed through
// the table. The scene now has a floor a table height below: a ball rolling
// off lands and stays there. And neither the operator's demos nor a palm
// pressed down onto the ball push it into the table.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {
namespace {

// The table's top face and footprint, and the floor, from the scene itself.
struct TableGeometry {
  explicit TableGeometry(const mjModel& m) {
    const int table = mj_name2id(&m, mjOBJ_GEOM, "table");
    const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
    EXPECT_GE(table, 0);
    EXPECT_GE(floor, 0) << "the task scene has no floor under its table";
    if (table < 0 || floor < 0) return;
    const mjtNum* pos = m.geom_pos + 3 * table;
    const mjtNum* half = m.geom_size + 3 * table;
    top_z_m = pos[2] + half[2];
    x_range_m = {pos[0] - half[0], pos[0] + half[0]};
    y_range_m = {pos[1] - half[1], pos[1] + half[1]};
    floor_z_m = m.geom_pos[3 * floor + 2];
  }
  bool over(const mjtNum* p) const {
    return p[0] > x_range_m[0] && p[0] < x_range_m[1] && p[1] > y_range_m[0] && p[1] < y_range_m[1];
  }
  double top_z_m = 0.0;
  std::array<double, 2> x_range_m{}, y_range_m{};
  double floor_z_m = 0.0;
};

double ball_radius_m(const mjModel& m) {
  return m.geom_size[3 * mj_name2id(&m, mjOBJ_GEOM, "ball")];
}

TEST(SimTaskBallTable, ABallRollingOffTheTableLandsOnTheFloorAndStaysThere) {
  const TaskSpec spec = load_task_spec(default_task_file("ball"));
  ModelPtr model = load_mujoco_model(spec.scene);
  DataPtr data(mj_makeData(model.get()));
  const mjModel& m = *model;
  const TableGeometry table(m);
  const double r = ball_radius_m(m);
  const int ball = mj_name2id(&m, mjOBJ_BODY, "ball");
  // On the table 50 mm from its +x edge, rolling toward it at 0.45 m/s (as the traced
  // demos' balls did after the rim).
  mjtNum* q = data->qpos + m.jnt_qposadr[m.body_jntadr[ball]];
  q[0] = table.x_range_m[1] - 0.05;
  q[1] = 0.0;
  q[2] = table.top_z_m + r;
  mjtNum* v = data->qvel + m.jnt_dofadr[m.body_jntadr[ball]];
  v[0] = 0.45;
  v[4] = 0.45 / r;  // rolling, not sliding
  for (int i = 0; i < 3000; ++i) mj_step(model.get(), data.get());
  const mjtNum* p = data->xpos + 3 * ball;
  EXPECT_FALSE(table.over(p));
  EXPECT_NEAR(p[2], table.floor_z_m + r, 0.003) << "the ball is not on the floor";
  EXPECT_LT(std::abs(data->qvel[m.jnt_dofadr[m.body_jntadr[ball]] + 2]), 0.01);
}

// The lowest the ball's centre went below its resting height on the table, while it was over
// the table, in a demo.
double deepest_into_table_m(TaskSpec spec, std::uint64_t seed) {
  TaskEngine engine(std::move(spec), seed);
  const mjModel& m = engine.model();
  const TableGeometry table(m);
  const double rest_z_m = table.top_z_m + ball_radius_m(m);
  const int ball = mj_name2id(&m, mjOBJ_BODY, "ball");
  double deepest_m = 0.0;
  while (!engine.done()) {
    engine.tick();
    const mjtNum* p = engine.data().xpos + 3 * ball;
    if (table.over(p)) deepest_m = std::max(deepest_m, rest_z_m - p[2]);
  }
  EXPECT_EQ(engine.instability_count(), 0);
  return deepest_m;
}

// The ball's soft contact (solimp width 4 mm) lets it sink a few millimetres under load; a
// ball pushed into or through the table would go well past that.
constexpr double kSoftContactDepthM = 0.008;

TEST(SimTaskBallTable, TheOperatorsDemosNeverPushTheBallIntoTheTable) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    EXPECT_LT(deepest_into_table_m(load_task_spec(default_task_file("ball")), seed),
              kSoftContactDepthM)
        << "seed " << seed;
  }
}

TEST(SimTaskBallTable, APalmPressedDownOntoTheBallDoesNotPushItIntoTheTable) {
  TaskSpec spec = load_task_spec(default_task_file("ball"));
  // The hand closes 50 mm lower than it should: the palm lands on the ball and keeps pushing
  // down on it (the hand itself passes through the table).
  spec.palm_offset_m[2] -= 0.05;
  EXPECT_LT(deepest_into_table_m(std::move(spec), 1), kSoftContactDepthM);
}

}  // namespace
}  // namespace seedumi
