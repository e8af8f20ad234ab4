// Run-time contact postures: closing the pre-shape on the scene's kinematics
// reproduces the offline tables for each type on its own object, and gives
// contact postures that touch for pairs the tables never had.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "drivers/sim/grasp_solver.hpp"
#include "drivers/sim/grasp_spread.hpp"

using namespace seedumi;

namespace {

SimHuman& human() {
  static SimHuman h;
  return h;
}

}  // namespace

TEST(GraspSolver, ReproducesTheTablesForEachTypeOnItsOwnObject) {
  HandSim& hand = human().hand();
  std::vector<double> closures;  // the non-thumb fingers of every pair
  for (const SimObject object : kCalibrationObjects) {
    const GraspType type = grasp_type_for(object);
    hand.set_object(object);
    const ContactSolve solve = solve_contact_posture(hand, type, preshape_posture(type));
    const JointVector table = contact_posture(type);
    double worst = 0.0;
    for (std::size_t j = 0; j < kJointCount; ++j)
      worst = std::max(worst, std::abs(solve.contact_rad[j] - table[j]));
    const auto used = grasp_fingers(type);
    std::size_t touched = 0;
    for (std::size_t f = 0; f < kFingerCount; ++f) touched += solve.touched[f] ? 1 : 0;
    std::printf("%s / %s: max |solved - table| %.3f rad, %zu fingers touched, closure",
                std::string(object_name(object)).c_str(),
                std::string(grasp_type_name(type)).c_str(), worst, touched);
    for (std::size_t f = 0; f < kFingerCount; ++f)
      if (used[f]) std::printf(" %.2f", solve.closure[f]);
    std::printf("\n");
    EXPECT_GE(touched, 2u) << object_name(object);
    // The fingers' pads stop where the tables put them (1 mm off); the
    // thumb's distal capsule meets the surface before its pad point does, so
    // it stops earlier along its path (docs/SIMULATION.md gives the figures).
    for (std::size_t f = 1; f < kFingerCount; ++f) {
      if (!used[f]) continue;
      closures.push_back(solve.closure[f]);
      EXPECT_GT(solve.closure[f], 0.5) << object_name(object) << " finger " << f;
      EXPECT_LT(solve.closure[f], 1.02) << object_name(object) << " finger " << f;
    }
    EXPECT_LT(worst, 0.5) << object_name(object);
  }
  std::sort(closures.begin(), closures.end());
  EXPECT_NEAR(closures[closures.size() / 2], 0.98, 0.03);  // most pads: where the tables put them
}

TEST(GraspSolver, LeavesTheHandAsItWas) {
  HandSim& hand = human().hand();
  hand.set_object(SimObject::RubberBall);
  hand.reset(relaxed_posture());
  const JointVector before = hand.positions();
  (void)solve_contact_posture(hand, GraspType::Spherical, preshape_posture(GraspType::Spherical));
  EXPECT_EQ(hand.positions(), before);
}

TEST(GraspSolver, FreeSpaceTouchesNothing) {
  HandSim& hand = human().hand();
  hand.set_object(SimObject::FreeSpace);
  const ContactSolve solve =
      solve_contact_posture(hand, GraspType::Spherical, preshape_posture(GraspType::Spherical));
  for (bool t : solve.touched) EXPECT_FALSE(t);
}

TEST(GraspSolver, EveryGraspTypeOfEveryObjectMakesContact) {
  for (const SimObject object : kCalibrationObjects) {
    const auto types = grasp_types_for(object);
    EXPECT_GE(types.size(), 2u) << object_name(object);
    for (const GraspOption& option : types) {
      const GraspType type = option.type;
      GraspIntent intent = randomised_intent(object);
      intent.grasp_types = {option};
      const GraspSpread s = grasp_spread(run_grasps(human(), intent, object, 1, 3));
      // The pre-shape starts clear of the object: contact comes from closing.
      EXPECT_GT(s.onset_min_s, intent.approach_s * 0.5)
          << object_name(object) << " " << grasp_type_name(type);
      EXPECT_EQ(s.no_contact_fraction, 0.0) << object_name(object) << " " << grasp_type_name(type);
      EXPECT_GE(s.two_finger_fraction, 2.0 / 3.0)
          << object_name(object) << " " << grasp_type_name(type);
    }
  }
}
