// bench_grasp_spread: how far apart the grasps of each calibration object are
// across seeds, Fixed against Randomised (contact onset, human-side joint
// angles at the end of the hold, fingers on the object, grasp types drawn).
// Prints JSON. Usage: bench_grasp_spread [grasps_per_object] [first_seed]
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "drivers/sim/grasp_spread.hpp"

using namespace seedumi;

int main(int argc, char** argv) {
  const auto count = static_cast<std::size_t>(argc > 1 ? std::atoi(argv[1]) : 20);
  const auto first = static_cast<std::uint64_t>(argc > 2 ? std::atoll(argv[2]) : 1);
  nlohmann::json out{
      {"benchmark", "grasp_spread"}, {"grasps_per_object", count}, {"first_seed", first}};
  SimHuman human;
  for (const GraspVariety variety : {GraspVariety::Fixed, GraspVariety::Randomised}) {
    nlohmann::json rows = nlohmann::json::array();
    for (const SimObject object : kCalibrationObjects) {
      const GraspIntent intent =
          variety == GraspVariety::Fixed ? default_intent(object) : randomised_intent(object);
      const GraspSpread s = grasp_spread(run_grasps(human, intent, object, first, count));
      rows.push_back({{"object", object_name(object)},
                      {"contact_onset_s", {s.onset_min_s, s.onset_max_s}},
                      {"hold_angle_range_mean_rad", s.hold_range_mean_rad},
                      {"hold_angle_range_max_rad", s.hold_range_max_rad},
                      {"two_finger_contact_fraction", s.two_finger_fraction},
                      {"no_contact_fraction", s.no_contact_fraction},
                      {"grasp_types", s.types}});
    }
    out[std::string(grasp_variety_name(variety))] = rows;
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
