#pragma once
// Motor babbling on the offline simulated robot (paper §4, M.1): a protocol's
// command trajectory goes through a CommandGuard (core/safety), exactly as on
// the real hand, to SimRobot in free space, and every tick's command, guarded
// command, robot-side encoder reading, joint positions and efforts are kept.
// Runs as fast as the CPU allows, reports progress and can be cancelled.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/episode/episode_header.hpp"
#include "core/mapping/babbling_protocol.hpp"
#include "core/safety/command_guard.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {

// resources/babbling/default.json (SEEDUMI_RESOURCES overrides the folder).
std::filesystem::path default_babbling_protocol_path();

struct BabblingSample {
  double t_s = 0.0;
  JointVector protocol_command_rad{};  // what the protocol asked for
  JointVector command_rad{};           // what the guard sent to the hand (q_t)
  JointVector encoder_rad{};           // robot-side exoskeleton reading e_t
  JointVector position_rad{};          // joint positions (ground truth)
  JointVector effort_nm{};
};

enum class CoverageCheck : std::uint8_t { Require = 0, Skip };

struct BabblingRunOptions {
  BabblingOverrides overrides;
  CommandGuardConfig guard;
  // A joint whose position range stays below this is reported as unmoved.
  double min_joint_range_rad = 0.1;
  CoverageCheck coverage = CoverageCheck::Require;
  // Called every progress_every_samples with (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
  // Called at the same moments with the latest tick, for live traces.
  std::function<void(const BabblingSample&)> latest_sample;
  std::size_t progress_every_samples = 1000;
  const std::atomic<bool>* cancel = nullptr;  // set to stop early; checked every tick
};

struct BabblingRun {
  std::vector<BabblingSample> samples;
  std::size_t planned_samples = 0;
  bool cancelled = false;
  GuardStatus guard;
  int physics_resets = 0;  // MuJoCo instabilities during the run
  JointCoverage coverage;
};

// Throws DegenerateRunError (naming the joints) when coverage is required and
// some joint never moved, ConfigError for a bad protocol or guard config.
BabblingRun run_babbling(SimRobot& robot, const BabblingProtocol& protocol,
                         const BabblingRunOptions& options = {});

// Writes a run as a babbling episode with the real Recorder (no video):
// robot_encoders, robot_commands (the guarded q_t) and robot_joint_state, the
// sim time as device time and start_host_ns + sim time as host time. The
// recorder never blocks its producer, so this paces itself on the queue depth
// instead of letting rows drop. `header.kind` is set to "babbling" when empty.
// Returns the footer; IoError / ConfigError from the recorder.
EpisodeFooter record_babbling_episode(const BabblingRun& run, const std::filesystem::path& folder,
                                      EpisodeHeader header, TimeNs start_host_ns,
                                      const std::atomic<bool>* cancel = nullptr);

}  // namespace seedumi
