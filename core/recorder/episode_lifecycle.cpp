#include "core/recorder/episode_lifecycle.hpp"

#include <exception>
#include <system_error>

#include "core/recorder/recovery.hpp"

namespace seedumi {

StartedEpisode start_episode_files(
    EpisodeStore& store, Catalog& catalog, const EpisodeRecord& record,
    const std::function<std::shared_ptr<Recorder>(const std::filesystem::path&)>& make_recorder) {
  StartedEpisode started{store.stage(record), nullptr};
  try {
    if (make_recorder) started.recorder = make_recorder(started.staged.dir);
    catalog.begin_episode(record);
  } catch (...) {
    // A crash between the two would leave a staged folder that recovery turns into a row; an
    // error here leaves nothing at all.
    started.recorder.reset();
    std::error_code ec;
    std::filesystem::remove_all(started.staged.dir, ec);
    throw;
  }
  return started;
}

SettledEpisode settle_episode_files(EpisodeStore& store, Catalog& catalog, const std::string& uid,
                                    StagedEpisode staged, FilesClosed closed, EpisodeStatus status,
                                    TimeNs ended_realtime_ns) {
  SettledEpisode out;
  if (closed == FilesClosed::Cleanly) {
    try {
      out.folder = store.commit(staged, std::string(episode_status_name(status)));
      catalog.finish_episode(uid, status, ended_realtime_ns,
                             store.relative_to_root(out.folder).string());
      EpisodeStore::release(staged);
      out.status = status;
      return out;
    } catch (const std::exception& e) {
      out.error = e.what();
    }
  }
  // The files could not be closed or moved (full disk, vanished folder): let go of the lock and
  // take the crash-recovery path now.
  staged.lock.release();
  out.folder = staged.dir;
  out.status = EpisodeStatus::Recording;
  try {
    for (const RecoveryOutcome& r : recover_abandoned(store, catalog)) {
      if (r.uid == uid && r.error.empty()) {
        out.folder = r.folder;
        out.status = EpisodeStatus::Recovered;
      }
    }
  } catch (const std::exception& e) {
    out.error += (out.error.empty() ? "" : "; ") + std::string("recovery failed: ") + e.what();
  }
  return out;
}

}  // namespace seedumi
