#pragma once
// What the episode browser drives: the catalog (CatalogEpisodeBackend in the
// studio, any double in tests) and the paired-replay launcher. Both speak the
// catalog's plain records, so the browser never sees SQL or the recorder.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

// Every call may throw seedumi::Error (IoError: the catalog is busy or
// unreadable, ConfigError: unknown uid, episode still recording, ...). The
// browser shows the message and carries on.
class EpisodeCatalogBackend {
 public:
  virtual ~EpisodeCatalogBackend() = default;
  virtual std::vector<EpisodeRecord> list(const EpisodeFilter& filter) const = 0;
  virtual std::vector<TaskRecord> tasks() const = 0;
  virtual void set_success(const std::string& uid, std::optional<bool> success) = 0;
  virtual void set_notes(const std::string& uid, const std::string& notes) = 0;
  virtual void discard(const std::string& uid) = 0;
  virtual void restore(const std::string& uid) = 0;
  // A human's replays follow from its replays' sources (each replay has one),
  // so the browser asks only this.
  virtual std::optional<ReplayLink> source_of(const std::string& replay_uid) const = 0;
  // The datasets the episode was exported into, oldest first (Catalog::exports_of_episode).
  virtual std::vector<EpisodeExport> exports_of(const std::string& uid) const = 0;
};

struct ReplayProgress {
  std::size_t episodes_done = 0;   // human episodes whose replay has finished
  std::size_t episodes_total = 0;  // human episodes in the batch
  double fraction = 0.0;           // of the whole batch, 0..1
  std::string current_uid;         // the human episode being replayed now
  std::string replay_uid;          // set when this update reports a new linked replay
};

enum class ReplayResult : std::uint8_t { Finished = 0, Cancelled, Failed };

struct ReplayOutcome {
  ReplayResult result = ReplayResult::Finished;
  std::vector<std::string> replay_uids;  // replays recorded and linked to their sources
  std::string error;                     // Failed: what went wrong, for the user
};

// Replays human episodes on the robot through the active mapping, recording
// one robot_replay episode per human episode and linking it to its source.
// The lead's real launcher runs the robot on its own thread; the browser only
// needs this much.
class ReplayLauncher {
 public:
  using ProgressFn = std::function<void(const ReplayProgress&)>;
  using FinishedFn = std::function<void(const ReplayOutcome&)>;

  virtual ~ReplayLauncher() = default;
  // The mapping the robot would replay through, for the user to read; empty
  // when none is active (the browser then refuses to start).
  virtual std::string active_mapping() const = 0;
  // Returns at once. `progress` is called zero or more times and `finished`
  // exactly once, all on the thread that called start (the GUI thread).
  // Throws seedumi::Error when it cannot start (already running, no mapping,
  // an uid that is not a human demo); no callback follows then.
  virtual void start(const std::vector<std::string>& human_uids, ProgressFn progress,
                     FinishedFn finished) = 0;
  // Asks the batch to stop after the episode in progress is safely ended;
  // finished(Cancelled) follows. A no-op when idle.
  virtual void cancel() = 0;
  virtual bool running() const = 0;
};

}  // namespace seedumi
