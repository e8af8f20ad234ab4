// CatalogRecording: one episode of paired replay or babbling, through the stage -> row -> commit
// sequence every episode shares (core/recorder/episode_lifecycle.hpp).
#include "app/pipelines/calibration/catalog_recording.hpp"

#include <chrono>
#include <thread>

#include "core/errors.hpp"
#include "core/recorder/episode_lifecycle.hpp"

namespace seedumi {

CatalogRecording::CatalogRecording(EpisodeStore& store, Catalog& catalog, EpisodeRecord record,
                                   std::optional<EpisodeHeader> header, EpisodeWriter writer,
                                   std::string replay_source_uid)
    : store_(store),
      catalog_(catalog),
      record_(std::move(record)),
      replay_source_uid_(std::move(replay_source_uid)) {
  if (writer == EpisodeWriter::OwnRecorder && !header)
    throw ConfigError("CatalogRecording: an own recorder needs a header");
  // The one stage -> row sequence of every episode (core/recorder/episode_lifecycle.hpp).
  std::function<std::shared_ptr<Recorder>(const std::filesystem::path&)> make_recorder;
  if (writer == EpisodeWriter::OwnRecorder) {
    make_recorder = [&header](const std::filesystem::path& dir) {
      RecorderOptions options;
      options.video = VideoMode::Off;
      return std::make_shared<Recorder>(dir, std::move(*header), options);
    };
  }
  StartedEpisode started = start_episode_files(store_, catalog_, record_, make_recorder);
  staged_.emplace(std::move(started.staged));
  recorder_ = std::move(started.recorder);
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
  std::shared_ptr<Recorder> recorder = std::move(recorder_);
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
  const SettledEpisode settled = settle_episode_files(
      store_, catalog_, record_.uid, std::move(staged),
      closed ? FilesClosed::Cleanly : FilesClosed::NotClosed,
      whole && !failed ? EpisodeStatus::Complete : EpisodeStatus::Recovered, ended_ns);
  if (settled.status == EpisodeStatus::Recording)
    throw IoError("episode " + record_.uid + " could not be closed (" + error + "; " +
                  settled.error + ") nor recovered; `seedumi recover` will retry");
  return {settled.status, settled.folder};
}

}  // namespace seedumi
