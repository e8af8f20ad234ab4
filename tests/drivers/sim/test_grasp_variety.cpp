// Grasp variety: Fixed grasps stay the grasps they always were; Randomised
// grasps are drawn from the seed (type, squeeze, contact posture, approach,
// uninvolved fingers), the same seed gives the same grasp, and the grasps
// still close on the object.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "drivers/sim/grasp_spread.hpp"
#include "drivers/sim/paired_replay.hpp"

using namespace seedumi;

namespace {

SimHuman& human() {
  static SimHuman h;  // one scene load for the whole suite
  return h;
}

double max_abs_diff(const JointVector& a, const JointVector& b) {
  double d = 0.0;
  for (std::size_t j = 0; j < kJointCount; ++j) d = std::max(d, std::abs(a[j] - b[j]));
  return d;
}

}  // namespace

TEST(GraspVariety, NamesRoundTrip) {
  for (const GraspVariety v : {GraspVariety::Fixed, GraspVariety::Randomised})
    EXPECT_EQ(grasp_variety_from_name(grasp_variety_name(v)), v);
  EXPECT_FALSE(grasp_variety_from_name("random"));
}

TEST(GraspVariety, FixedDrawIsTheNominalGraspAndTheTablePlan) {
  const GraspIntent intent = default_intent(SimObject::RigidBlock);
  EXPECT_EQ(intent.variety, GraspVariety::Fixed);
  for (std::uint64_t seed : {1u, 2u, 99u}) {
    const GraspDraw d = draw_grasp(intent, seed);
    EXPECT_EQ(d.type, GraspType::TripodPrecision);
    EXPECT_EQ(d.squeeze, 1.0);
    EXPECT_EQ(d.approach.offset_m, (std::array<double, 3>{}));
    EXPECT_EQ(d.contact_offset_rad, JointVector{});
    const MotionPlan plan = MotionPlan::grasp(intent, seed);
    EXPECT_EQ(plan.start_posture(), preshape_posture(GraspType::TripodPrecision));
    EXPECT_EQ(plan.target(plan.phases()[3].first - 0.01, MotionPlan::Tremor::Off),
              closed_posture(GraspType::TripodPrecision, 1.0));
  }
}

TEST(GraspVariety, RandomisedDrawIsDeterministicPerSeedAndDiffersAcrossSeeds) {
  const GraspIntent intent = randomised_intent(SimObject::RubberBall);
  const GraspDraw a = draw_grasp(intent, 7);
  const GraspDraw b = draw_grasp(intent, 7);
  const GraspDraw c = draw_grasp(intent, 8);
  EXPECT_EQ(a.squeeze, b.squeeze);
  EXPECT_EQ(a.approach.offset_m, b.approach.offset_m);
  EXPECT_EQ(a.contact_offset_rad, b.contact_offset_rad);
  EXPECT_NE(a.squeeze, c.squeeze);
  EXPECT_NE(a.approach.offset_m, c.approach.offset_m);
  EXPECT_NE(a.contact_offset_rad, c.contact_offset_rad);
  const GraspRanges& r = intent.ranges;
  for (std::uint64_t seed = 1; seed < 40; ++seed) {
    const GraspDraw d = draw_grasp(intent, seed);
    const auto option = std::find_if(intent.grasp_types.begin(), intent.grasp_types.end(),
                                     [&](const GraspOption& o) { return o.type == d.type; });
    ASSERT_NE(option, intent.grasp_types.end());
    EXPECT_GE(d.squeeze, option->squeeze_min);
    EXPECT_LE(d.squeeze, option->squeeze_max);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(d.approach.offset_m[k]), r.approach_offset_m);
      EXPECT_LE(std::abs(d.approach.rotation_rad[k]), r.approach_angle_rad);
    }
  }
}

TEST(GraspVariety, RandomisedDrawsEveryListedTypeAndMovesTheIdleFingers) {
  GraspIntent intent = randomised_intent(SimObject::RigidBlock);
  intent.grasp_types = {GraspOption{GraspType::TripodPrecision}, GraspOption{GraspType::Pinch}};
  std::map<GraspType, int> seen;
  double idle_spread = 0.0;
  for (std::uint64_t seed = 1; seed < 30; ++seed) {
    const GraspDraw d = draw_grasp(intent, seed);
    ++seen[d.type];
    const GraspPostures p = table_postures(d);
    // Ring and little are not used by either type: their posture moves.
    const std::size_t ring = HandLayout::index(Finger::Ring, 2);
    idle_spread =
        std::max(idle_spread, std::abs(p.contact_rad[ring] - contact_posture(d.type)[ring]));
  }
  EXPECT_GT(seen[GraspType::TripodPrecision], 0);
  EXPECT_GT(seen[GraspType::Pinch], 0);
  EXPECT_GT(idle_spread, 0.2);
}

TEST(GraspVariety, RandomisedTracesRepeatPerSeedAndPartAcrossSeeds) {
  const GraspIntent intent = randomised_intent(SimObject::FoamCylinder);
  const HumanTrace a = human().run(intent, SimObject::FoamCylinder, 3);
  const HumanTrace b = human().run(intent, SimObject::FoamCylinder, 3);
  const HumanTrace c = human().run(intent, SimObject::FoamCylinder, 4);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); i += 97)
    ASSERT_EQ(a.samples[i].encoder_rad, b.samples[i].encoder_rad) << "sample " << i;
  const GraspOutcome oa = grasp_outcome(a);
  const GraspOutcome oc = grasp_outcome(c);
  // Not a near-copy: the hold posture differs by far more than tremor (3 mrad).
  EXPECT_GT(max_abs_diff(oa.hold_position_rad, oc.hold_position_rad), 0.03);
}

TEST(GraspVariety, RandomisedGraspsStillCloseOnEveryCalibrationObject) {
  for (const SimObject object : kCalibrationObjects) {
    const auto outcomes = run_grasps(human(), randomised_intent(object), object, 1, 4);
    const GraspSpread s = grasp_spread(outcomes);
    EXPECT_EQ(s.no_contact_fraction, 0.0) << object_name(object);
    EXPECT_GE(s.two_finger_fraction, 0.75) << object_name(object);
  }
}

TEST(GraspVariety, TheRobotReplaysTheDemoFromTheSameApproach) {
  SimRobot robot;
  const GraspIntent intent = randomised_intent(SimObject::RubberBall);
  const PairedEpisode e = paired_replay(human(), robot, intent, SimObject::RubberBall, 11);
  ASSERT_FALSE(e.steps.empty());
  const MountPose h =
      human().hand().approach_pose(SimObject::RubberBall, draw_grasp(intent, 11).approach);
  const mjData& d = robot.hand().data();
  const int id = robot.hand().index().mocap;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(d.mocap_pos[3 * id + k], h.position_m[static_cast<std::size_t>(k)], 1e-12);
  const MountPose nominal = robot.hand().grasp_pose(SimObject::RubberBall);
  double moved = 0.0;
  for (std::size_t k = 0; k < 3; ++k)
    moved = std::max(moved, std::abs(h.position_m[k] - nominal.position_m[k]));
  EXPECT_GT(moved, 1e-4);
}
