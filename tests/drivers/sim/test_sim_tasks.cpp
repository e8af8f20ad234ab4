// The task scenes: start poses reproducible from the seed, and each task's
// success detector on a scripted success and a scripted miss (sim states set
// by hand, so the verdicts do not depend on the operator's skill).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/tasks/task_detectors.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {
namespace {

struct Scratch {
  explicit Scratch(const TaskSpec& spec) : model(load_mujoco_model(spec.scene)) {
    data.reset(mj_makeData(model.get()));
    mj_forward(model.get(), data.get());
  }
  void place(const char* body, double x, double y, double z) {
    const int b = mj_name2id(model.get(), mjOBJ_BODY, body);
    const int mocap = model->body_mocapid[b];
    if (mocap >= 0) {
      data->mocap_pos[3 * mocap] = x;
      data->mocap_pos[3 * mocap + 1] = y;
      data->mocap_pos[3 * mocap + 2] = z;
    } else {
      double* q = data->qpos + model->jnt_qposadr[model->body_jntadr[b]];
      q[0] = x;
      q[1] = y;
      q[2] = z;
    }
  }
  ModelPtr model;
  DataPtr data;
};

ContactState thumb_and_two_fingers() {
  ContactState c;
  c.finger_in_contact = {true, true, true, false, false};
  c.contact_count = 3;
  return c;
}

TEST(SimTasks, StartPosesAreReproducibleFromTheSeed) {
  for (const char* name : {"spray", "ball", "wipe"}) {
    const TaskSpec spec = load_task_spec(default_task_file(name));
    const ModelPtr model = load_mujoco_model(spec.scene);
    const auto a = draw_start_poses(spec, *model, 7);
    const auto b = draw_start_poses(spec, *model, 7);
    const auto c = draw_start_poses(spec, *model, 8);
    ASSERT_EQ(a.size(), spec.randomise.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].position_m, b[i].position_m) << name;
      EXPECT_EQ(a[i].yaw_rad, b[i].yaw_rad) << name;
      EXPECT_NE(a[i].position_m, c[i].position_m) << name;
      const BodyRange& r = spec.randomise[i];
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_LE(std::abs(a[i].position_m[k] - r.center_m[k]), r.half_range_m[k] + 1e-12) << name;
      }
    }
  }
}

TEST(SimTasks, EngineStartsWhereTheSeedSaysAndDrawsTheOperatorFromIt) {
  const TaskSpec spec = load_task_spec(default_task_file("ball"));
  TaskEngine a(spec, 3), b(spec, 3), c(spec, 4);
  EXPECT_EQ(a.operator_draws(), b.operator_draws());
  EXPECT_NE(a.operator_draws().at("release_delay_s"), c.operator_draws().at("release_delay_s"));
  const int ball = mj_name2id(&a.model(), mjOBJ_BODY, "ball");
  EXPECT_NEAR(a.data().xpos[3 * ball], a.start_poses()[0].position_m[0], 1e-9);
  EXPECT_NEAR(a.data().xpos[3 * ball + 1], a.start_poses()[0].position_m[1], 1e-9);
  EXPECT_EQ(a.detector_name(), "ball_in_basket");
}

TEST(SimTasks, SprayDetectorNeedsThePressWhileGrasped) {
  const TaskSpec spec = load_task_spec(default_task_file("spray"));
  Scratch s(spec);
  const int q = s.model->jnt_qposadr[mj_name2id(s.model.get(), mjOBJ_JOINT, "spray_actuator")];
  const auto run = [&](double depth_m, const ContactState& hand) {
    auto d = make_detector(spec, *s.model);
    s.data->qpos[q] = depth_m;
    mj_kinematics(s.model.get(), s.data.get());
    for (int i = 0; i < 100; ++i) d->update(*s.model, *s.data, hand);
    return d->verdict();
  };
  const TaskVerdict pressed = run(0.0045, thumb_and_two_fingers());
  EXPECT_EQ(pressed.outcome, TaskOutcome::Success) << pressed.reason;
  EXPECT_EQ(pressed.detector, "spray_press");
  EXPECT_EQ(run(0.0015, thumb_and_two_fingers()).outcome, TaskOutcome::Failure);  // too shallow
  EXPECT_EQ(run(0.0045, ContactState{}).outcome, TaskOutcome::Failure);  // nobody holds the can
  // The power grasp's palm counts as one of the thumb's two opposing supports.
  ContactState palm_grip;
  palm_grip.finger_in_contact = {true, false, false, false, true};
  palm_grip.palm_in_contact = true;
  palm_grip.contact_count = 3;
  EXPECT_EQ(run(0.0045, palm_grip).outcome, TaskOutcome::Success);
  palm_grip.palm_in_contact = false;  // thumb and one finger: not a hold
  EXPECT_EQ(run(0.0045, palm_grip).outcome, TaskOutcome::Failure);
}

TEST(SimTasks, BallDetectorWantsTheBallAtRestInTheBasket) {
  const TaskSpec spec = load_task_spec(default_task_file("ball"));
  Scratch s(spec);
  const auto verdict = [&](double x, double y, double z) {
    auto d = make_detector(spec, *s.model);
    s.place("basket", 0.5, -0.12, 0.0);
    s.place("ball", x, y, z);
    mj_kinematics(s.model.get(), s.data.get());
    d->update(*s.model, *s.data, ContactState{});
    return d->verdict();
  };
  const TaskVerdict in = verdict(0.51, -0.13, 0.04);
  EXPECT_EQ(in.outcome, TaskOutcome::Success) << in.reason;
  EXPECT_EQ(in.detector, "ball_in_basket");
  EXPECT_EQ(verdict(0.40, 0.12, 0.0325).outcome, TaskOutcome::Failure);  // never moved
  EXPECT_EQ(verdict(0.50, -0.12, 0.15).outcome, TaskOutcome::Failure);   // still above it
}

TEST(SimTasks, WipeDetectorCountsTheCellsThePadPressedOn) {
  const TaskSpec spec = load_task_spec(default_task_file("wipe"));
  Scratch s(spec);
  const double cx = 0.47, cy = 0.05;
  const auto wipe = [&](const std::vector<std::array<double, 2>>& path) {
    auto d = make_detector(spec, *s.model);
    s.place("wipe_region", cx, cy, 0.0);
    for (const auto& p : path) {
      s.place("wipe_pad", p[0], p[1], 0.017);  // 3 mm into the table: a pressing contact
      mj_forward(s.model.get(), s.data.get());
      d->update(*s.model, *s.data, ContactState{});
    }
    return d->verdict();
  };
  std::vector<std::array<double, 2>> sweep;
  for (double y : {cy - 0.025, cy + 0.025})
    for (double x = cx - 0.06; x <= cx + 0.06 + 1e-9; x += 0.005) sweep.push_back({x, y});
  const TaskVerdict full = wipe(sweep);
  EXPECT_EQ(full.outcome, TaskOutcome::Success) << full.reason;
  EXPECT_GT(full.metric, 0.95);
  const TaskVerdict spot = wipe({{cx, cy}});
  EXPECT_EQ(spot.outcome, TaskOutcome::Failure) << spot.reason;
  EXPECT_LT(spot.metric, 0.5);
}

}  // namespace
}  // namespace seedumi
