#pragma once
// The episode catalog: one SQLite file (catalog.sqlite in the data root) that
// indexes sessions, episodes, tasks, objects, operators, replay links, fitted
// mappings and dataset exports.
// Several processes (CLI and studio) may open the same file at once: WAL mode
// and a busy timeout serialise their writes. One Catalog object belongs to one
// thread at a time. Schema and semantics: docs/CATALOG.md.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

// The schema version this build writes (PRAGMA user_version).
// 1: the first schema. 2: episode_markers. 3: mapping_models. 4:
// dataset_exports and dataset_export_episodes. 5: eval_campaigns, eval_cells
// and eval_rollouts. Older catalogs are upgraded in place when opened, one
// version per transaction.
inline constexpr int kCatalogSchemaVersion = 5;

struct CatalogOptions {
  // How long a write waits for another process's write before IoError.
  int busy_timeout_ms = 10'000;
};

class Catalog {
 public:
  // Opens or creates the catalog. IoError: folder missing or unwritable, file
  // unreadable. FormatError: not SQLite, corrupt, not a SEED-UMI catalog, or
  // written by a newer version. An existing file is never recreated.
  explicit Catalog(std::filesystem::path file, CatalogOptions options = {});
  ~Catalog();
  Catalog(Catalog&&) noexcept;
  Catalog& operator=(Catalog&&) noexcept;
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  const std::filesystem::path& path() const;
  int schema_version() const;
  std::string journal_mode() const;

  // Sessions. The operator is registered on first use.
  void create_session(const SessionRecord& session);
  void end_session(const std::string& uid, TimeNs ended_ns);
  std::optional<SessionRecord> get_session(const std::string& uid) const;
  std::vector<SessionRecord> sessions() const;

  // Inserts the episode with status recording. The catalog sets id, status,
  // ended_ns, status_before_discard and the created/updated times; success,
  // trims, notes, path and mapping are taken from the record. ConfigError:
  // duplicate or unsafe uid, unknown session, unknown task or object (the
  // message lists the valid names), invalid trim.
  std::int64_t begin_episode(const EpisodeRecord& episode);
  // recording -> complete or recovered. The path is relative to the data root
  // and must stay inside it; empty means no files reached the disk.
  void finish_episode(const std::string& uid, EpisodeStatus status, TimeNs ended_ns,
                      const std::string& relative_path);
  // Crash recovery: recording -> recovered.
  void mark_recovered(const std::string& uid, TimeNs ended_ns, const std::string& relative_path);
  std::optional<EpisodeRecord> get_episode(const std::string& uid) const;
  std::vector<EpisodeRecord> list_episodes(const EpisodeFilter& filter = {}) const;
  std::vector<EpisodeRecord> episodes_in_status(EpisodeStatus status) const;
  std::size_t count_episodes(const EpisodeFilter& filter = {}) const;

  void set_success(const std::string& uid, std::optional<bool> success);
  void set_notes(const std::string& uid, const std::string& notes);
  // Episode-relative ns. ConfigError unless both >= 0 and in < out.
  void set_trim(const std::string& uid, std::optional<TimeNs> trim_in_ns,
                std::optional<TimeNs> trim_out_ns);

  // Reviewers' timeline markers. t_ns is episode-relative. ConfigError for
  // an unknown episode, t_ns < 0 or after the episode's end (ended_ns -
  // started_ns, when it has ended), or a label over kMaxMarkerLabelBytes.
  // Returns the new marker's id.
  static constexpr std::size_t kMaxMarkerLabelBytes = 256;
  std::int64_t add_marker(const std::string& uid, TimeNs t_ns, const std::string& label);
  // ConfigError for an unknown episode or a marker id that is not one of its markers.
  void remove_marker(const std::string& uid, std::int64_t marker_id);
  // Ordered by time, then by when they were added. ConfigError for an unknown episode.
  std::vector<EpisodeMarker> markers_of(const std::string& uid) const;

  // The bin. discard keeps the files and remembers the status; restore puts
  // it back. Both are no-ops when already in the wanted state; ConfigError
  // for an episode still recording.
  void discard(const std::string& uid);
  void restore(const std::string& uid);
  std::vector<EpisodeRecord> bin_contents() const;
  // For each discarded episode, oldest first: delete_files(record), then its
  // rows and links. Each episode is one write transaction that holds the
  // catalog's write lock while its files are deleted, so nobody can restore
  // an episode whose files are going. An exception from delete_files stops
  // the loop and propagates; that episode and later ones stay in the bin.
  // delete_files must treat already missing files as deleted (a crash may
  // have happened after the files went and before the rows did), and must
  // delete nothing for an empty relative_path (an episode without files).
  std::size_t empty_bin(const std::function<void(const EpisodeRecord&)>& delete_files);

  // ConfigError unless human is a human_demo and replay a robot_replay with no source yet.
  void link_replay(const std::string& human_uid, const std::string& replay_uid,
                   const std::string& mapping_uid);
  std::vector<ReplayLink> replays_of(const std::string& human_uid) const;
  std::optional<ReplayLink> source_of(const std::string& replay_uid) const;

  // Fitted mappings (docs/CATALOG.md). register_mapping adds a candidate (or a
  // rejected model when its validation failed); ConfigError for a duplicate or
  // unsafe uid, an empty rig, an unknown parent, a path outside the data root.
  void register_mapping(const MappingRecord& mapping);
  // Makes the mapping its rig's active one and retires the previous active one,
  // in one transaction. ConfigError for an unknown uid or a model whose
  // validation failed: such a model is never activated.
  void activate_mapping(const std::string& uid);
  // active -> retired (the rig then has no active mapping), candidate -> rejected.
  void retire_mapping(const std::string& uid);
  void reject_mapping(const std::string& uid);
  std::optional<MappingRecord> get_mapping(const std::string& uid) const;
  std::optional<MappingRecord> active_mapping(const std::string& rig) const;
  // Newest first; an empty rig lists every rig's.
  std::vector<MappingRecord> mappings(const std::string& rig = {}) const;
  // Records the mapping that drove an episode (robot replays, teleoperation);
  // ConfigError for an unknown episode or mapping.
  void set_episode_mapping(const std::string& episode_uid, const std::string& mapping_uid);

  // Dataset exports (docs/CATALOG.md, schema version 4). begin_export records
  // a run of an exporter with status writing; the catalog sets status, the
  // counts, the manifest and finished_ns, and started_ns when it is 0.
  // ConfigError naming the uid for a duplicate or unsafe uid, an unknown
  // format or condition, P-/P+ without a mapping or T with one, an unknown
  // mapping, an empty path or a relative one that leaves the data root.
  // Appending to a dataset is a new export with the same path.
  void begin_export(const DatasetExportRecord& dataset_export);
  // Records that an episode went into the export as the dataset's episode
  // dataset_episode_index. ConfigError for an unknown export or episode, an
  // export that is no longer writing, an episode already in it, an index
  // already taken in it, or a negative index or frame count.
  void add_exported_episode(const std::string& export_uid, const std::string& episode_uid,
                            std::int64_t dataset_episode_index, std::int64_t frames);
  // writing -> complete, failed or cancelled. The counts are what this export
  // wrote; manifest_sha256 is 64 hex digits or empty. ConfigError for an
  // unknown export, one not writing, status writing, negative counts, a
  // malformed digest or finished_ns before started_ns.
  void finish_export(const std::string& uid, ExportStatus status, std::int64_t episodes,
                     std::int64_t frames, std::int64_t bytes, const std::string& manifest_sha256,
                     TimeNs finished_ns);
  std::optional<DatasetExportRecord> get_export(const std::string& uid) const;
  // Newest first (started_ns, then uid); nullopt lists every format.
  std::vector<DatasetExportRecord> exports(std::optional<ExportFormat> format = std::nullopt) const;
  // The exports the episode went into, newest first, each with the episode's
  // place there. ConfigError for an unknown episode.
  std::vector<EpisodeExport> exports_of_episode(const std::string& episode_uid) const;
  // The export's episodes in dataset order. ConfigError for an unknown export.
  std::vector<ExportedEpisode> exported_episodes(const std::string& export_uid) const;

  // Evaluation campaigns (docs/CATALOG.md, schema version 5). register_campaign
  // stores a new campaign with its cells in one transaction; registering it
  // again with the same definition is a no-op (a resumed run). ConfigError
  // for an unsafe name, no cells, a duplicate cell, a cell with rollouts < 1,
  // or a name already used by a different definition.
  void register_campaign(const EvalCampaignRecord& campaign,
                         const std::vector<EvalCellRecord>& cells);
  std::optional<EvalCampaignRecord> get_campaign(const std::string& name) const;
  // Oldest first.
  std::vector<EvalCampaignRecord> campaigns() const;
  // In the order they were registered. ConfigError for an unknown campaign.
  std::vector<EvalCellRecord> campaign_cells(const std::string& name) const;
  // Files a rollout episode under its cell. ConfigError for an unknown cell
  // or episode, an episode that is not a rollout, or one already filed.
  void add_campaign_rollout(const EvalRolloutRecord& rollout);
  // The campaign's rollouts, oldest first (an episode emptied from the bin
  // leaves its campaign too). ConfigError for an unknown campaign.
  std::vector<EvalRolloutRecord> campaign_rollouts(const std::string& name) const;

  std::vector<TaskRecord> tasks() const;
  std::vector<ObjectRecord> objects() const;
  std::vector<std::string> operators() const;
  // ConfigError when the name exists or is not an identifier ([a-z][a-z0-9_]*).
  void add_task(const TaskRecord& task);
  void add_object(const ObjectRecord& object);
  void add_operator(const std::string& name);  // no-op when present

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
