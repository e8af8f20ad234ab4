#pragma once
// How different the grasps of one object are across seeds: the figures that
// show whether Randomised grasps are more than near-copies of each other
// (bench_grasp_spread prints them; docs/SIMULATION.md quotes them).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "drivers/sim/sim_human.hpp"

namespace seedumi {

struct GraspOutcome {
  GraspType type = GraspType::Power;
  double squeeze = 1.0;
  double contact_onset_s = -1.0;       // first contact with the object (-1: none)
  JointVector hold_position_rad{};     // human-side joint angles at the end of the hold
  std::size_t fingers_in_contact = 0;  // at the end of the hold
};
GraspOutcome grasp_outcome(const HumanTrace& trace);

struct GraspSpread {
  std::size_t grasps = 0;
  double onset_min_s = 0.0;
  double onset_max_s = 0.0;
  double hold_range_mean_rad = 0.0;          // per joint max - min at hold, mean over the 20 joints
  double hold_range_max_rad = 0.0;           // the widest joint
  double two_finger_fraction = 0.0;          // grasps with >= 2 fingers on the object at hold
  double no_contact_fraction = 0.0;          // grasps that never touched it
  std::map<std::string, std::size_t> types;  // grasp type name -> count
};
GraspSpread grasp_spread(const std::vector<GraspOutcome>& outcomes);

// Runs the intent on one object for every seed in [first_seed, first_seed + count).
std::vector<GraspOutcome> run_grasps(SimHuman& human, const GraspIntent& intent, SimObject object,
                                     std::uint64_t first_seed, std::size_t count);

}  // namespace seedumi
