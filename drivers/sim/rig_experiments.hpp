#pragma once
// The rig's standard calibration experiments, offline and fast: for free
// space and each of the five objects, one paired replay (human grasp, robot
// replay through the ideal free-space mapping) and one command-deflection run
// (the same command in free space and against the object), plus a load sweep
// (deflection against squeeze). `seedumi rig` prints them; with an export
// folder they also go to CSV for scripts/plots/plot_rig.py.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "drivers/sim/rig_export.hpp"
#include "drivers/sim/sim_rig_config.hpp"

namespace seedumi {

struct RigExperiments {
  std::vector<RigSummaryRow> rows;           // free space first, then the five objects
  std::vector<DeflectionResult> load_sweep;  // every object at each squeeze
  double simulated_s = 0.0;                  // physics time simulated (both hands)
};

inline constexpr std::array<double, 4> kLoadSweepSqueeze{0.25, 0.5, 1.0, 1.5};

// Writes, when export_dir is set: paired_<object>.csv, summary.csv, load.csv,
// grasp_<object>.csv (the hand's geometry at the end of each hold), linkage.csv
// (every joint's encoder reading over its range: design and both units).
RigExperiments run_rig_experiments(const SimRigConfig& config, std::uint64_t seed,
                                   const std::optional<std::filesystem::path>& export_dir);

// Capsules, spheres and boxes of the hand (and the object) as they stand now:
// name, type, centre, rotation matrix, size, group; for plots of the grasps.
void write_geometry_csv(const std::filesystem::path& path, const HandSim& hand);

}  // namespace seedumi
