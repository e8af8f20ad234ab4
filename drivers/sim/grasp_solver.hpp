#pragma once
// Contact postures computed at run time for any (object, grasp type) pair:
// from the grasp type's pre-shape, each used finger closes along its closing
// direction on the scene's kinematics until its phalanges come within
// pad_gap_m of the object's surface (MuJoCo collision queries, no physics),
// wherever the object and the approach put it. The closure the operator
// means lies past that contact by the grasp type's closing delta times the
// squeeze. The offline tables (grasp_postures.cpp) are what this gives for
// each type on its own object at the nominal pose (test_grasp_solver checks
// how closely).
#include <array>

#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/hand_sim.hpp"

namespace seedumi {

struct ContactSolveOptions {
  double pad_gap_m = 0.001;  // the tables' 1 mm off the surface
  double max_closure = 2.0;  // in units of the pre-shape-to-table-contact motion
  double march_step = 0.05;  // coarse search, then bisection
  int bisections = 12;
  double search_m = 0.05;            // distances beyond this are not resolved
  double start_clearance_m = 0.002;  // no phalanx this close to the object in the pre-shape
  double max_back_off = 1.0;         // a pre-shape in the object opens this far at most
};

struct ContactSolve {
  JointVector preshape_rad{};  // the pre-shape, opened where it was in the object
  JointVector contact_rad{};
  // Per finger: whether it reached the surface within max_closure, and how
  // far it closed (0: pre-shape, 1: as far as the table's contact posture).
  // A used finger that reaches nothing stops at closure 1.
  std::array<bool, kFingerCount> touched{};
  std::array<double, kFingerCount> closure{};
};

// The hand must have the object selected and the mount at the grasp's
// approach (HandSim::set_object, set_approach). Its state is left as it was.
ContactSolve solve_contact_posture(HandSim& hand, GraspType type, const JointVector& preshape_rad,
                                   const ContactSolveOptions& options = {});

// Pre-shape from the draw (table_postures), opened where it starts in the
// object; contact solved in the hand's scene; closure past it by the draw's
// squeeze; uninvolved fingers lifted clear of the object where the draw put
// them in it.
GraspPostures solved_postures(HandSim& hand, const GraspDraw& draw,
                              const ContactSolveOptions& options = {});

}  // namespace seedumi
