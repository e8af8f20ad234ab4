#pragma once
// The session panel's backend in the studio: the data root, the catalog and a
// recording controller on the rig's hub. Opening it runs crash recovery, as
// every start of either executable does.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/studio/studio_options.hpp"
#include "core/catalog/catalog.hpp"
#include "core/recorder/recording_controller.hpp"
#include "core/recorder/recovery.hpp"
#include "core/storage/episode_store.hpp"
#include "widgets/session_backend.hpp"

namespace seedumi::studio {

class StudioRig;

class RecorderSession final : public SessionBackend {
 public:
  // IoError / FormatError when the data root or its catalog cannot be opened.
  RecorderSession(const std::optional<std::filesystem::path>& data_dir, StreamHub& hub,
                  const std::string& rig_name, RecorderOptions options = {});
  ~RecorderSession() override;

  const DataRoot& root() const { return store_->root(); }
  Catalog& catalog() { return *catalog_; }
  const std::string& session_uid() const { return controller_->session_uid(); }
  const std::vector<RecoveryOutcome>& recovered_at_start() const { return recovered_; }
  const std::vector<std::filesystem::path>& recorded_folders() const { return folders_; }
  bool recording() const { return controller_->recording(); }
  // The rig the next episode's header names (follows apply_setup's rebuilds).
  const std::string& rig_name() const { return controller_->rig(); }
  std::string recorder_failure() const { return controller_->recorder_failure(); }

  std::vector<SessionChoice> tasks() const override;
  std::vector<SessionChoice> objects() const override;
  QString start_episode(const SessionEpisodeRequest& request) override;
  SessionEpisodeResult stop_episode() override;
  void set_success(const QString& uid, std::optional<bool> success) override;
  void discard(const QString& uid) override;

  // Sim tasks and teleoperation on the studio's rig (recorder_session_task.cpp); without a rig
  // (tests) the SessionBackend defaults apply.
  // The setup starts as what the rig runs: a task rig file runs its task.
  void attach_rig(StudioRig* rig);
  SessionSetup current_setup() const override { return setup_; }
  std::vector<SessionChoice> sim_tasks() const override;
  std::vector<SessionMappingChoice> teleop_mappings() const override;
  void apply_setup(const SessionSetup& setup) override;
  std::optional<SessionTaskStart> task_start() const override;
  bool task_demo_finished() const override;
  TeleopLinkState teleop_state() const override;
  QString teleop_state_text() const override;
  void estop() override;
  void request_resume() override;

 private:
  void prepare_task_episode(EpisodeRequest& request);
  void note_task_start();
  std::optional<SessionVerdict> task_verdict_for_episode();

  std::unique_ptr<EpisodeStore> store_;
  std::unique_ptr<Catalog> catalog_;
  std::vector<RecoveryOutcome> recovered_;
  std::unique_ptr<RecordingController> controller_;  // last member: stops first
  std::vector<std::filesystem::path> folders_;
  StudioRig* rig_ = nullptr;
  SessionSetup setup_;
  std::uint64_t recording_demo_ = 0;  // the task demo the episode in progress records
  bool recording_ = false;
};

// The setup --task/--method/--mapping ask for, to apply before the session starts; none when
// neither --task nor --method was given (the rig keeps what it runs). --method teleop without
// --mapping takes the catalog's first validated mapping; --mapping may name one that failed
// validation (said on stderr, and in the Session panel). ConfigError naming the flag when the
// setup cannot be had.
std::optional<SessionSetup> session_setup_from_options(const StudioOptions& options,
                                                       RecorderSession& session);

}  // namespace seedumi::studio
