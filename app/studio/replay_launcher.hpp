#pragma once
// The studio's paired-replay launcher: the episode browser's ReplayLauncher over the real
// pipeline (app/pipelines/calibration/paired_replay_catalog.hpp). start() checks the request and
// loads the mapping on the GUI thread, so a bad uid or mapping is refused at once; the robot then
// runs on a worker thread with its own catalog connection, and every callback is queued back to the
// GUI thread. Destroying the launcher cancels the batch and waits for the tick in progress.
#include <QObject>
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/browser/episode_backend.hpp"

namespace seedumi::studio {

class StudioReplayLauncher final : public QObject, public ReplayLauncher {
  Q_OBJECT

 public:
  // gui_catalog: the session's catalog (GUI thread), used to check requests and find the
  // mapping. mapping_override: the studio's --mapping folder; empty: find_replay_mapping().
  StudioReplayLauncher(DataRoot root, const Catalog& gui_catalog, std::string rig,
                       std::optional<std::filesystem::path> mapping_override,
                       QObject* parent = nullptr);
  ~StudioReplayLauncher() override;

  std::string active_mapping() const override;
  void start(const std::vector<std::string>& human_uids, ProgressFn progress,
             FinishedFn finished) override;
  void cancel() override;
  bool running() const override { return running_; }

  // The source active_mapping() names; nullopt when there is none.
  std::optional<ReplayMappingSource> mapping_source() const;

 private:
  void join_worker();

  DataRoot root_;
  const Catalog& gui_catalog_;
  std::string rig_;
  std::optional<std::filesystem::path> mapping_override_;
  CancelSource cancel_;
  bool running_ = false;  // GUI thread only
  std::thread worker_;
};

}  // namespace seedumi::studio
