#pragma once
// Plain records of the episode catalog. The catalog speaks these structs at its
// boundary; SQL stays inside core/catalog.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/time/clock.hpp"

namespace seedumi {

enum class EpisodeKind : std::uint8_t {
  HumanDemo = 0,  // the operator wears the exoskeleton
  RobotReplay,    // the robot replays a human episode through a mapping
  Babbling,       // motor babbling for the first mapping fit
  Teleoperation,  // live exoskeleton -> robot commands
  Rollout,        // an autonomous policy run
};
inline constexpr std::size_t kEpisodeKindCount = 5;

// recording is transient: the recorder is writing the episode. After a crash
// the next start finds it still recording and marks it recovered.
enum class EpisodeStatus : std::uint8_t {
  Recording = 0,
  Complete,
  Recovered,
  Discarded,  // in the bin: files kept until the bin is emptied
};
inline constexpr std::size_t kEpisodeStatusCount = 4;

// Names as stored in the database ("human_demo", "recording", ...).
std::string_view episode_kind_name(EpisodeKind kind);
std::optional<EpisodeKind> episode_kind_from_name(std::string_view name);
std::string_view episode_status_name(EpisodeStatus status);
std::optional<EpisodeStatus> episode_status_from_name(std::string_view name);

struct SessionRecord {
  std::string uid;
  TimeNs started_ns = 0;  // realtime
  std::optional<TimeNs> ended_ns;
  std::string operator_name;  // empty: none
  std::string station;        // collection station or rig name
  std::string notes;
};

struct EpisodeRecord {
  std::int64_t id = 0;  // set by the catalog
  std::string uid;
  std::string session_uid;  // empty: not part of a session
  EpisodeKind kind = EpisodeKind::HumanDemo;
  std::string task;           // a tasks() name, empty: none (babbling has no task)
  std::string object;         // an objects() name, empty: none
  std::string operator_name;  // registered on first use, empty: none
  TimeNs started_ns = 0;      // realtime
  std::optional<TimeNs> ended_ns;
  EpisodeStatus status = EpisodeStatus::Recording;
  // Only while discarded: the status restore() puts back.
  std::optional<EpisodeStatus> status_before_discard;
  std::optional<bool> success;       // nullopt: not labelled yet
  std::optional<TimeNs> trim_in_ns;  // episode-relative; nullopt: untrimmed
  std::optional<TimeNs> trim_out_ns;
  std::string notes;
  std::string relative_path;  // episode folder, relative to the data root
  std::string mapping_uid;    // mapping used to command the robot, empty: none
  TimeNs created_ns = 0;      // set by the catalog (realtime)
  TimeNs updated_ns = 0;
};

struct TaskRecord {
  std::string name;  // identifier, e.g. screw_driving
  std::string title;
  std::string description;
};

struct ObjectRecord {
  std::string name;  // identifier, e.g. rigid_block
  std::string title;
  std::string size;
  std::string shape;
  std::string stiffness;
  std::string grasp_type;
  std::string description;
};

// A human episode and one robot replay of it, with the mapping that drove the robot.
struct ReplayLink {
  std::string human_uid;
  std::string replay_uid;
  std::string mapping_uid;
  TimeNs created_ns = 0;
};

// A timeline marker a reviewer put on an episode (the catalog's, not the
// operator's marks recorded in the episode file).
struct EpisodeMarker {
  std::int64_t id = 0;  // the catalog's, for remove_marker
  std::string episode_uid;
  TimeNs t_ns = 0;  // episode-relative (the clock of trims), >= 0
  std::string label;
  TimeNs created_ns = 0;  // realtime
};

// A fitted encoder-to-command mapping (an artifact folder in the data root).
enum class MappingStatus : std::uint8_t { Candidate = 0, Active, Retired, Rejected };
enum class MappingValidation : std::uint8_t { Passed = 0, Failed };
std::string_view mapping_status_name(MappingStatus status);
std::optional<MappingStatus> mapping_status_from_name(std::string_view name);

struct MappingRecord {
  std::string uid;
  std::string rig;            // e.g. "sim", or a rig file's name
  std::string kind;           // "p_plus", "p_minus", "polynomial"
  std::string relative_path;  // the artifact folder, relative to the data root
  MappingStatus status = MappingStatus::Candidate;
  MappingValidation validation = MappingValidation::Passed;
  std::string metrics_json = "{}";  // the evaluation that judged it
  std::string parent_uid;           // the mapping it was fine-tuned from (empty: none)
  std::string notes;
  TimeNs created_ns = 0;
  std::optional<TimeNs> activated_ns;
};

// A dataset written for a policy trainer (core/export), one row per run of
// an exporter. Appending to an existing dataset is a new export with the
// same path, so a path's exports, oldest first, tell how it grew.
enum class ExportFormat : std::uint8_t {
  LeRobot = 1,  // LeRobot v3.0 parquet tables (pi0.5, LeRobot's trainers)
  Act,          // ACT's per-episode HDF5
  Robomimic,    // robomimic's single HDF5
  Zarr,         // Diffusion Policy's zarr replay buffer
};
// The training condition of the dataset: P- and P+ are built through a
// mapping (P- the base fit, P+ the fine-tuned one), which the export must
// name; T through none.
enum class ExportCondition : std::uint8_t { T = 1, PMinus, PPlus };
// writing is transient, like an episode's recording: the exporter is running.
enum class ExportStatus : std::uint8_t { Writing = 1, Complete, Failed, Cancelled };

// Names as stored in the database: "lerobot", "act", "robomimic", "zarr";
// "T", "P-", "P+"; "writing", "complete", "failed", "cancelled". A value
// outside the enum has no name (empty).
std::string_view export_format_name(ExportFormat format);
std::optional<ExportFormat> export_format_from_name(std::string_view name);
std::string_view export_condition_name(ExportCondition condition);
std::optional<ExportCondition> export_condition_from_name(std::string_view name);
std::string_view export_status_name(ExportStatus status);
std::optional<ExportStatus> export_status_from_name(std::string_view name);

struct DatasetExportRecord {
  std::string uid;  // make_export_uid
  ExportFormat format = ExportFormat::LeRobot;
  ExportCondition condition = ExportCondition::T;
  std::string mapping_uid;  // required for P- and P+, empty for T
  // The dataset: absolute, or relative to the data root (and inside it).
  std::string path;
  ExportStatus status = ExportStatus::Writing;  // set by the catalog
  // What this export wrote (for an append, what it appended), set by
  // finish_export.
  std::int64_t episodes = 0;
  std::int64_t frames = 0;
  std::int64_t bytes = 0;
  std::string options_json = "{}";  // the exporter's settings, for a rerun
  std::string manifest_sha256;      // 64 lowercase hex digits, empty: none
  TimeNs started_ns = 0;            // realtime; 0: the catalog's clock
  std::optional<TimeNs> finished_ns;
  std::string notes;  // e.g. why it failed
};

// One catalog episode inside an export: where it landed in the dataset.
struct ExportedEpisode {
  std::string export_uid;
  std::string episode_uid;
  std::int64_t dataset_episode_index = 0;  // the dataset's own episode number
  std::int64_t frames = 0;                 // frames of it the dataset holds
};

// An export an episode went into, with its place there (exports_of_episode).
struct EpisodeExport {
  DatasetExportRecord dataset;
  ExportedEpisode entry;
};

// An evaluation campaign (core/eval, schema version 5): its definition as
// normalised JSON, its cells, and which rollout episodes each cell filed.
struct EvalCampaignRecord {
  std::string name;
  std::string definition_json;  // core/eval campaign_to_json
  TimeNs created_ns = 0;        // set by the catalog
};

struct EvalCellRecord {
  std::string campaign;
  std::string task;
  std::string backbone;
  ExportCondition condition = ExportCondition::T;
  std::string policy;  // as the campaign gives it
  int rollouts = 0;    // planned
};

// A rollout episode filed for a cell, with how the run ended (the rollout
// pipeline's rollout_end_name: "completed", "cancelled", ...).
struct EvalRolloutRecord {
  std::string campaign;
  std::string task;
  std::string backbone;
  ExportCondition condition = ExportCondition::T;
  std::string episode_uid;
  std::string end;
  TimeNs filed_ns = 0;  // set by the catalog
};

enum class SuccessFilter : std::uint8_t { Any = 0, Success, Failure, Unlabelled };
enum class DiscardedEpisodes : std::uint8_t { Exclude = 0, Include };
enum class EpisodeSortKey : std::uint8_t { StartedAt = 0, Duration, Task, Object, Operator };
enum class SortDirection : std::uint8_t { Ascending = 0, Descending };

struct EpisodeFilter {
  std::optional<EpisodeKind> kind;
  // Asking for EpisodeStatus::Discarded lists the bin whatever `discarded` says.
  std::optional<EpisodeStatus> status;
  std::optional<std::string> task;
  std::optional<std::string> object;
  std::optional<std::string> session_uid;
  SuccessFilter success = SuccessFilter::Any;
  std::optional<TimeNs> since_ns;  // started_ns >= since_ns
  std::optional<TimeNs> until_ns;  // started_ns < until_ns
  // Case-insensitive (ASCII) substring of task, object, operator or notes.
  std::string text;
  DiscardedEpisodes discarded = DiscardedEpisodes::Exclude;
  EpisodeSortKey sort_key = EpisodeSortKey::StartedAt;
  SortDirection sort_direction = SortDirection::Ascending;
  std::optional<std::size_t> limit;
};

// Sortable, filesystem-safe uids: "ep-20261212T045012-123-00001a2b" (UTC time,
// milliseconds, 8 hex digits of the caller's random number). ConfigError
// for a time before 1970.
std::string make_episode_uid(TimeNs realtime_ns, std::uint32_t random);
std::string make_session_uid(TimeNs realtime_ns, std::uint32_t random);
std::string make_mapping_uid(TimeNs realtime_ns, std::uint32_t random);
std::string make_export_uid(TimeNs realtime_ns, std::uint32_t random);

}  // namespace seedumi
