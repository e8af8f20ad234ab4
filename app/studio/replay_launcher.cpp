#include "app/studio/replay_launcher.hpp"

#include <QMetaObject>
#include <memory>

#include "core/errors.hpp"

namespace seedumi::studio {

StudioReplayLauncher::StudioReplayLauncher(DataRoot root, const Catalog& gui_catalog,
                                           std::string rig,
                                           std::optional<std::filesystem::path> mapping_override,
                                           QObject* parent)
    : QObject(parent),
      root_(std::move(root)),
      gui_catalog_(gui_catalog),
      rig_(std::move(rig)),
      mapping_override_(std::move(mapping_override)) {}

StudioReplayLauncher::~StudioReplayLauncher() {
  // Queued callbacks to this object die with it; the worker only has to stop.
  cancel_.cancel();
  join_worker();
}

void StudioReplayLauncher::join_worker() {
  if (worker_.joinable()) worker_.join();
}

std::optional<ReplayMappingSource> StudioReplayLauncher::mapping_source() const {
  std::optional<ReplayMappingSource> given;
  if (mapping_override_)
    given = ReplayMappingSource{ReplayMappingKind::Learned, *mapping_override_};
  try {
    return find_replay_mapping(root_, gui_catalog_, rig_, given);
  } catch (const std::exception&) {
    return std::nullopt;  // a busy catalog: no mapping to show now; start() says why
  }
}

std::string StudioReplayLauncher::active_mapping() const {
  const auto source = mapping_source();
  if (!source) return {};
  const std::filesystem::path p = source->path.lexically_normal();
  return (p.has_filename() ? p : p.parent_path()).filename().string();
}

void StudioReplayLauncher::start(const std::vector<std::string>& human_uids, ProgressFn progress,
                                 FinishedFn finished) {
  if (running_) throw ConfigError("a paired replay is already running");
  std::optional<ReplayMappingSource> given;
  if (mapping_override_)
    given = ReplayMappingSource{ReplayMappingKind::Learned, *mapping_override_};
  const auto source = find_replay_mapping(root_, gui_catalog_, rig_, given);
  if (!source)
    throw ConfigError("no active mapping for rig '" + rig_ +
                      "': calibrate one (seedumi-calibrate "
                      "calibrate all --activate) or start the studio with --mapping FOLDER");
  check_replay_sources(gui_catalog_, human_uids);
  // Loaded here so a mapping that does not fit is refused before anything runs.
  auto mapping =
      std::make_shared<ReplayMapping>(ReplayMapping::load(*source, kDefaultReplayHistoryK));
  join_worker();  // the previous batch's thread has already said finished
  running_ = true;
  cancel_.reset();
  auto on_progress = std::make_shared<ProgressFn>(std::move(progress));
  auto on_finished = std::make_shared<FinishedFn>(std::move(finished));
  worker_ = std::thread([this, mapping, uids = human_uids, on_progress, on_finished] {
    ReplayOutcome outcome;
    try {
      Catalog catalog(root_.catalog_path());  // a catalog belongs to one thread
      PairedReplayOptions o;
      o.rig = rig_;
      o.cancel = cancel_.token();
      o.progress_every_ticks = 100;
      o.progress = [this, on_progress](const PairedReplayProgress& p) {
        const ReplayProgress rp{p.episodes_done, p.episodes_total, p.fraction, p.human_uid,
                                p.replay_uid};
        QMetaObject::invokeMethod(
            this, [on_progress, rp] { (*on_progress)(rp); }, Qt::QueuedConnection);
      };
      const PairedReplayBatch batch = replay_human_episodes(root_, catalog, uids, *mapping, o);
      outcome.replay_uids = batch.complete_replay_uids();
      outcome.result = !batch.error.empty() ? ReplayResult::Failed
                       : batch.cancelled    ? ReplayResult::Cancelled
                                            : ReplayResult::Finished;
      outcome.error = batch.error;
    } catch (const std::exception& e) {
      outcome.result = ReplayResult::Failed;
      outcome.error = e.what();
    }
    QMetaObject::invokeMethod(
        this,
        [this, on_finished, outcome] {
          running_ = false;
          (*on_finished)(outcome);
        },
        Qt::QueuedConnection);
  });
}

void StudioReplayLauncher::cancel() {
  if (running_) cancel_.cancel();
}

}  // namespace seedumi::studio
