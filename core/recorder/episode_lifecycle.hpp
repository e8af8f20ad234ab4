#pragma once
// The one stage -> row -> commit sequence of an episode, shared by the RecordingController (live
// recording) and the pipelines' own recordings (paired replay, motor babbling). Files first,
// then the catalog row, so a row never points at nothing; at the end the folder is committed and
// the row finished, or, when the files could not be closed or moved, crash recovery salvages
// what was flushed, so a row never stays 'recording' while anything can be saved.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

struct StartedEpisode {
  StagedEpisode staged;
  std::shared_ptr<Recorder> recorder;  // nullptr when the caller writes the file itself
};

// Stages the folder, makes the recorder in it (make_recorder may return nullptr) and begins the
// catalog row. On any failure the staged folder is removed and the error rethrown.
StartedEpisode start_episode_files(
    EpisodeStore& store, Catalog& catalog, const EpisodeRecord& record,
    const std::function<std::shared_ptr<Recorder>(const std::filesystem::path&)>& make_recorder);

// How the episode's files ended.
enum class FilesClosed : std::uint8_t { Cleanly = 1, NotClosed };

struct SettledEpisode {
  // Complete or Recovered; Recording when neither the commit nor recovery could settle it (the
  // folder stays staged, and the next start or `seedumi recover` retries).
  EpisodeStatus status = EpisodeStatus::Recording;
  std::filesystem::path folder;
  std::string error;  // why the commit or recovery failed (empty when it settled cleanly)
};

// Commits the staged folder and finishes the row with `status` (Complete or Recovered) when the
// files were closed cleanly; otherwise, or when the commit fails, releases the lock and settles
// the episode through crash recovery.
SettledEpisode settle_episode_files(EpisodeStore& store, Catalog& catalog, const std::string& uid,
                                    StagedEpisode staged, FilesClosed closed, EpisodeStatus status,
                                    TimeNs ended_realtime_ns);

}  // namespace seedumi
