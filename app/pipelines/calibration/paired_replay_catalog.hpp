#pragma once
// Paired replay over the catalog (paper §4, M.2): human_demo episodes from the data root are
// streamed, at their recorded timing, through a mapping (a learned artifact folder or the
// polynomial baseline) and a CommandGuard to the simulated robot; each replay is recorded with
// the real Recorder as a robot_replay episode and linked to its source in the catalog.
//
// Time: the replay's clock starts at the source's first human_encoders sample. The robot runs at
// its 1 kHz tick as fast as the CPU allows; tick k (t_k = k ms) first feeds the mapping every
// human sample with t <= t_k, so a slower or jittery human stream holds its latest command. The
// command of tick k is stamped t_k, the encoders and joint state measured after that 1 ms physics
// step t_k + 1 ms, both on host time `replay_origin_host_ns` + t (header extra), so
// paired_dataset.hpp can put the two episodes on one clock.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/mapping/history.hpp"
#include "core/safety/command_guard.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

enum class ReplayMappingKind : std::uint8_t {
  Learned = 0,
  Polynomial,
  // A sim oracle, as a floor for the baselines: q = the sim robot unit's exact static inverse of
  // the human reading (the unit SimRobot wears by default, SimRobotConfig::exo_seed). No file.
  RobotUnitInverse,
};
// "learned", "polynomial", "robot_unit_inverse" (the replays' mapping_kind header extra).
std::string replay_mapping_kind_name(ReplayMappingKind kind);

struct ReplayMappingSource {
  ReplayMappingKind kind = ReplayMappingKind::Learned;
  std::filesystem::path path;  // Learned: an artifact folder; Polynomial: its JSON file
  // Added to every command (a per-joint offset baseline: P- plus the mean free-space residual).
  JointVector command_offset_rad{};
  // RobotUnitInverse: the seed of the unit the robot wears in this run (absent: the rig's
  // default unit, SimRobotConfig::exo_seed).
  std::optional<std::uint64_t> robot_exo_seed{};
};

inline constexpr std::size_t kDefaultReplayHistoryK = 4;  // the rig's K (CalibrationOptions)

// A mapping ready to stream: one human reading in, one command out.
class ReplayMapping {
 public:
  // IoError (missing), FormatError (corrupt), ConfigError (joint order or K differ from the
  // rig's, an input layout that is not the history layout of core/mapping/history.hpp, a name
  // that cannot be a catalog uid); each names the file.
  // `uid`: the name recorded on the replays (episodes.mapping_uid); empty: from the path, as
  // below (a polynomial.json beside an artifact would otherwise be just "polynomial").
  static ReplayMapping load(const ReplayMappingSource& source, std::size_t history_length_k,
                            const std::string& uid = {});
  ReplayMapping(ReplayMapping&&) noexcept;
  ReplayMapping& operator=(ReplayMapping&&) noexcept;
  ~ReplayMapping();

  // The uid given to load, else the folder name (Learned) or file stem (Polynomial): catalog
  // episodes.mapping_uid.
  const std::string& uid() const;
  const ReplayMappingSource& source() const;
  std::size_t history_length_k() const;
  // The feature set its model was trained on (from its stored input layout); Off for the others.
  HistoryMemory history_memory() const;

  // Starts a new stream (a new episode).
  void reset();
  // Feeds one reading; the command for it, or nullopt when the mapping could not give one
  // (a non-finite input before any valid reading, a libtorch failure): the caller holds.
  std::optional<JointVector> command(const TimedEncoderReading& reading);

 private:
  std::optional<JointVector> raw_command(const TimedEncoderReading& reading);
  struct Impl;
  explicit ReplayMapping(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct PairedReplayProgress {
  std::size_t episodes_done = 0;   // replays finished (linked) so far
  std::size_t episodes_total = 0;  // human episodes in the batch
  double fraction = 0.0;           // of the whole batch, 0..1
  std::string human_uid;           // the episode being replayed ("" once all are done)
  std::string replay_uid;          // set in the update that reports a newly linked replay
};

struct PairedReplayOptions {
  std::size_t history_length_k = kDefaultReplayHistoryK;
  CommandGuardConfig guard;
  std::string rig = "sim";                // only the simulated robot for now
  std::string station = "paired-replay";  // the catalog session's station
  std::function<void(const PairedReplayProgress&)> progress;
  std::size_t progress_every_ticks = 250;
  CancelToken cancel;  // checked every tick
  // The exoskeleton unit the sim robot wears (absent: the rig's default, SimRobotConfig).
  std::optional<std::uint64_t> robot_exo_seed{};
};

enum class ReplayEnd : std::uint8_t {
  Complete = 0,  // the whole source was replayed
  Cancelled,     // stopped by the cancel flag: recovered, noted, in the bin
  Failed,        // guard fault or recorder failure: recovered, noted, in the bin
};

struct ReplayedEpisode {
  std::string human_uid;
  std::string replay_uid;
  ReplayEnd end = ReplayEnd::Complete;
  EpisodeStatus status = EpisodeStatus::Complete;  // catalog status before any discard
  std::filesystem::path folder;
  std::size_t ticks = 0;          // robot ticks recorded
  std::size_t human_samples = 0;  // source samples fed to the mapping
  double duration_s = 0.0;        // replay length on its own clock
  GuardStatus guard;
  std::string note;  // why it ended early
};

struct PairedReplayBatch {
  std::string session_uid;               // the catalog session the replays belong to
  std::vector<ReplayedEpisode> replays;  // every replay recorded, partial ones included
  bool cancelled = false;
  std::string error;  // non-empty: the batch stopped here; earlier replays are kept
  std::vector<std::string> complete_replay_uids() const;
};

// The mapping a replay on `rig` goes through, in one place so the CLI and the studio agree: the
// explicit one when given; else the rig's active mapping in the catalog; else the newest
// artifact folder (with metadata.json) under <data root>/mappings/. nullopt when there is none.
std::optional<ReplayMappingSource> find_replay_mapping(
    const DataRoot& root, const Catalog& catalog, const std::string& rig,
    const std::optional<ReplayMappingSource>& explicit_source = std::nullopt);

// Checks, before anything runs, that every uid is a finished (complete or recovered, not
// discarded) human_demo with a folder; ConfigError naming the first bad uid. Empty list too.
void check_replay_sources(const Catalog& catalog, const std::vector<std::string>& human_uids);

// The batch. Throws (nothing recorded) for bad uids or a mapping that does not load; a problem
// with one episode (unreadable file, no human_encoders rows, guard fault) ends the batch with
// `error` set, after that episode's partial replay is finished as recovered and put in the bin.
PairedReplayBatch replay_human_episodes(const DataRoot& root, Catalog& catalog,
                                        const std::vector<std::string>& human_uids,
                                        ReplayMapping& mapping,
                                        const PairedReplayOptions& options = {});

}  // namespace seedumi
