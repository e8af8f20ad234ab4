#pragma once
// One episode recorded outside the RecordingController (paired replay, motor babbling) on disk
// and in the catalog, through the same stage -> row -> commit sequence
// (core/recorder/episode_lifecycle.hpp): the files are staged, the row begins as recording,
// and finish() commits the folder and settles the row. An episode never stays 'recording': one
// abandoned by an exception is settled as recovered, noted and put in the bin (restorable).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "core/catalog/catalog.hpp"
#include "core/episode/episode_header.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

// Who writes the episode file: the recording's own Recorder, or the caller into staged_dir()
// (e.g. record_babbling_episode, which makes its own Recorder there).
enum class EpisodeWriter : std::uint8_t { OwnRecorder = 0, Caller };

class CatalogRecording {
 public:
  // `replay_source_uid`: for a robot_replay, the human episode it is linked to even when
  // abandoned. `header` is needed for EpisodeWriter::OwnRecorder only.
  CatalogRecording(EpisodeStore& store, Catalog& catalog, EpisodeRecord record,
                   std::optional<EpisodeHeader> header, EpisodeWriter writer,
                   std::string replay_source_uid = {});
  CatalogRecording(const CatalogRecording&) = delete;
  CatalogRecording& operator=(const CatalogRecording&) = delete;
  ~CatalogRecording();

  Recorder& recorder() { return *recorder_; }  // OwnRecorder only
  const std::filesystem::path& staged_dir() const { return staged_->dir; }
  const std::string& uid() const { return record_.uid; }
  const EpisodeRecord& record() const { return record_; }

  // OwnRecorder: waits until the writer has drained half the stream's queue (the recorder never
  // blocks its producer, and the sim produces far faster than real time).
  void wait_for_room(StreamKind kind);

  // Closes the files (OwnRecorder), moves the folder into place and finishes the row: complete
  // when `whole` and the files were closed cleanly, else recovered. For EpisodeWriter::Caller,
  // `files_closed` says whether the caller's recorder stopped cleanly. Returns the status and
  // the final folder; IoError when the files could be neither closed nor recovered.
  std::pair<EpisodeStatus, std::filesystem::path> finish(bool whole, TimeNs ended_ns,
                                                         bool files_closed = true);

 private:
  EpisodeStore& store_;
  Catalog& catalog_;
  EpisodeRecord record_;
  std::string replay_source_uid_;
  std::optional<StagedEpisode> staged_;
  std::shared_ptr<Recorder> recorder_;
};

}  // namespace seedumi
