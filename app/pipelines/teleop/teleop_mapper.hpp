#pragma once
// What turns the operator's encoder stream into hand commands in the
// teleoperation loop: one human reading in, one command out. The learned
// mapping is the catalog's artifact run through ReplayMapping, the very
// feature code (HistoryBuilder) and inference that paired replay and
// `calibrate evaluate` use; the simulator's ideal inverse stays only as an
// explicit debugging choice (TeleopMapping::SimIdealDebug).
#include <memory>
#include <optional>
#include <string>

#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/catalog/catalog.hpp"
#include "core/mapping/history.hpp"
#include "core/storage/data_root.hpp"
#include "core/teleop/teleop_stats.hpp"

namespace seedumi {

class TeleopMapper {
 public:
  virtual ~TeleopMapper() = default;
  virtual TeleopMapping kind() const = 0;
  virtual const std::string& uid() const = 0;
  // Forgets the stream's history (a new episode, a resume after a loss).
  virtual void reset() = 0;
  // nullopt: no command for this reading (non-finite input before any valid one, an inference
  // failure); the loop holds the previous one.
  virtual std::optional<JointVector> command(const TimedEncoderReading& reading) = 0;
};

// A loaded learned mapping (the uid is the one ReplayMapping was loaded with).
std::unique_ptr<TeleopMapper> learned_teleop_mapper(ReplayMapping mapping);

// The catalog's mapping `uid` (P- or P+), with the K its metadata says. ConfigError naming the
// uid when it is not in the catalog; IoError / FormatError / ConfigError from the artifact.
std::unique_ptr<TeleopMapper> load_learned_teleop_mapper(const DataRoot& root,
                                                         const Catalog& catalog,
                                                         const std::string& uid);

// Debug only: the robot-worn unit's static inverse applied to the human reading (what the sim
// rig's built-in mirror does); uid "sim-ideal-debug".
std::unique_ptr<TeleopMapper> sim_ideal_debug_mapper(std::uint64_t robot_exo_seed);

}  // namespace seedumi
