// CatalogRecording: stage -> row -> commit, shared by paired replay and the babbling stage.
#include "app/pipelines/calibration/catalog_recording.hpp"

#include <chrono>
#include <thread>

#include "core/errors.hpp"
#include "core/recorder/recovery.hpp"

namespace seedumi {

CatalogRecording::CatalogRecording(EpisodeStore& store, Catalog& catalog, EpisodeRecord record,
                                   std::optional<EpisodeHeader> header, EpisodeWriter writer,
                                   std::string replay_source_uid)
    : store_(store),
      catalog_(catalog),
      record_(std::move(record)),
      replay_source_uid_(std::move(replay_source_uid)) {
  // Files first, then the row (as RecordingController): a row never points at nothing.
  staged_.emplace(store_.stage(record_));
  try {
    if (writer == EpisodeWriter::OwnRecorder) {
      if (!header) throw ConfigError("CatalogRecording: an own recorder needs a header");
      RecorderOptions options;
      options.video = VideoMode::Off;
      recorder_ = std::make_unique<Recorder>(staged_->dir, std::move(*header), options);
    }
    catalog_.begin_episode(record_);
  } catch (...) {
    recorder_.reset();
    std::error_code ec;
    std::filesystem::remove_all(staged_->dir, ec);
    staged_.reset();
    throw;
  }
}

CatalogRecording::~CatalogRecording() {
  // Only reached without finish() after an exception: never leave a 'recording' row, and file
  // the partial episode like a cancelled one (linked, noted, in the bin).
  if (!staged_) return;
  try {
    finish(false, record_.started_ns, recorder_ != nullptr);
    if (!replay_source_uid_.empty())
      catalog_.link_replay(replay_source_uid_, record_.uid, record_.mapping_uid);
    catalog_.set_notes(record_.uid, record_.notes + "; partial episode (stopped by an error)");
    catalog_.discard(record_.uid);
  } catch (...) {
  }
}

void CatalogRecording::wait_for_room(StreamKind kind) {
  while (!recorder_->failed()) {
    const auto c = recorder_->counters(kind);
    if (c.queue_depth * 2 < c.queue_capacity) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::pair<EpisodeStatus, std::filesystem::path> CatalogRecording::finish(bool whole,
                                                                         TimeNs ended_ns,
                                                                         bool files_closed) {
  std::unique_ptr<Recorder> recorder = std::move(recorder_);
  StagedEpisode staged = std::move(*staged_);
  staged_.reset();
  std::string error;
  bool closed = files_closed;
  bool failed = false;
  if (recorder) {
    try {
      recorder->stop();
    } catch (const std::exception& e) {
      error = e.what();
      closed = false;
    }
    failed = recorder->failed();
    recorder.reset();
  }
  if (closed) {
    const EpisodeStatus status =
        whole && !failed ? EpisodeStatus::Complete : EpisodeStatus::Recovered;
    const std::filesystem::path folder =
        store_.commit(staged, std::string(episode_status_name(status)));
    catalog_.finish_episode(record_.uid, status, ended_ns,
                            store_.relative_to_root(folder).string());
    EpisodeStore::release(staged);
    return {status, folder};
  }
  // The files could not be closed: crash recovery salvages what was flushed and settles the
  // row, so it never stays 'recording'.
  staged.lock.release();
  for (const RecoveryOutcome& r : recover_abandoned(store_, catalog_))
    if (r.uid == record_.uid && r.error.empty()) return {EpisodeStatus::Recovered, r.folder};
  throw IoError("episode " + record_.uid + " could not be closed (" + error +
                ") nor recovered; `seedumi recover` will retry");
}

}  // namespace seedumi
