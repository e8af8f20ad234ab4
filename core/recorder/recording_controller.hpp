#pragma once
// One collection session: starts and stops episodes on a hub, keeping the
// staging folder, the recorder and the catalog in step. Called from one
// control thread (the GUI thread or the CLI's main thread).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

struct EpisodeRequest {
  EpisodeKind kind = EpisodeKind::HumanDemo;
  std::string task;
  std::string object;
  std::string operator_name;
  std::string notes;
  std::string mapping_uid;
  // Free-form header keys (EpisodeHeader::extra), e.g. a rollout's policy and seed.
  std::map<std::string, std::string> header_extra;
};

struct EpisodeSummary {
  std::string uid;
  std::filesystem::path folder;  // final folder, or the staging folder if it could not be moved
  EpisodeStatus status = EpisodeStatus::Complete;
  TimeNs duration_ns = 0;
  TimeNs stop_to_ready_ns = 0;  // from stop_episode() entry until a new start is possible
  std::vector<StreamCounters> streams;
  std::string error;  // non-empty when the recorder failed: what was flushed is kept
};

class RecordingController {
 public:
  RecordingController(EpisodeStore& store, Catalog& catalog, StreamHub& hub,
                      RecorderOptions options, std::string station, std::string rig);
  ~RecordingController();  // stops an episode in progress and ends the session
  RecordingController(const RecordingController&) = delete;
  RecordingController& operator=(const RecordingController&) = delete;

  const std::string& session_uid() const { return session_uid_; }
  // ConfigError: already recording, unknown task/object. IoError: folder or codec trouble.
  std::string start_episode(const EpisodeRequest& request);
  EpisodeSummary stop_episode();  // ConfigError when nothing is recording
  void mark(const std::string& text);
  // The rig the next episodes are recorded on (their header names it): the studio rebuilds its
  // rig for a sim task mid-session. ConfigError while an episode records.
  void set_rig(std::string rig);
  const std::string& rig() const { return rig_; }
  bool recording() const { return recorder_ != nullptr; }
  std::optional<std::string> current_uid() const;
  TimeNs current_started_monotonic_ns() const { return started_monotonic_ns_; }
  std::string recorder_failure() const { return recorder_ ? recorder_->failure() : std::string(); }

 private:
  EpisodeHeader make_header(const EpisodeRecord& record,
                            const std::map<std::string, std::string>& extra) const;
  void emit_event(EventKind kind, const std::string& text);

  EpisodeStore& store_;
  Catalog& catalog_;
  StreamHub& hub_;
  RecorderOptions options_;
  std::string rig_;
  std::string session_uid_;
  std::mt19937 rng_;  // uid suffixes
  std::shared_ptr<Recorder> recorder_;
  std::optional<StagedEpisode> staged_;
  EpisodeRecord record_;
  TimeNs started_monotonic_ns_ = 0;
};

}  // namespace seedumi
