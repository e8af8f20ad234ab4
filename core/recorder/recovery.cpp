#include "core/recorder/recovery.hpp"

#include <algorithm>

#include "core/episode/episode_reader.hpp"
#include "core/episode/episode_recovery.hpp"
#include "core/errors.hpp"
#include "core/storage/manifest.hpp"
#include "core/video/video_reader.hpp"

namespace seedumi {
namespace {

// Brings the staged HDF5 file to a closed state: the recovered copy replaces it.
void recover_table_file(const std::filesystem::path& dir, RecoveryOutcome& out) {
  const auto staged = dir / kEpisodeFile;
  const auto rebuilt = dir / "episode.recovered.h5";
  std::error_code ec;
  std::filesystem::remove(rebuilt, ec);  // left over from a recovery that itself died
  const RecoveryReport report = recover_episode_file(staged, rebuilt);
  for (const auto& s : report.streams) {
    out.streams.push_back({s.stream, s.rows_recovered, s.last_t_host_ns});
  }
  std::filesystem::rename(rebuilt, staged);
}

void probe_video(const std::filesystem::path& dir, RecoveryOutcome& out) {
  const auto video = dir / kVideoFile;
  if (!std::filesystem::exists(video)) return;
  try {
    const VideoProbe probe = VideoReader::probe(video);
    out.video_frames = probe.frame_count;
  } catch (const Error& e) {
    // Killed before the first fragment was complete: keep the bytes, say so.
    out.video_frames = 0;
    out.note += " video unreadable (" + std::string(e.what()) + ");";
  }
}

TimeNs last_sample_realtime(const std::filesystem::path& episode_file, TimeNs fallback) {
  try {
    auto reader = EpisodeReader::open(episode_file);
    TimeNs last = -1;
    for (const auto& s : reader.streams()) {
      if (s.rows > 0) last = std::max(last, s.last_t_host_ns);
    }
    if (last < 0) return fallback;
    return reader.header().header.start_anchor.to_realtime(last);
  } catch (const Error&) {
    return fallback;
  }
}

void settle_catalog_row(Catalog& catalog, EpisodeStore& store, const EpisodeRecord& staged_record,
                        RecoveryOutcome& out, TimeNs ended_ns) {
  const auto rel = store.relative_to_root(out.folder).string();
  auto row = catalog.get_episode(out.uid);
  if (!row) {
    // The crash came between staging and the catalog insert: rebuild the row.
    EpisodeRecord r = staged_record;
    if (!catalog.get_session(r.session_uid)) {
      SessionRecord session;
      session.uid = r.session_uid;
      session.started_ns = r.started_ns;
      session.station = "recovered";
      catalog.create_session(session);
    }
    catalog.begin_episode(r);
    row = catalog.get_episode(out.uid);
    out.note += " catalog row rebuilt from stage.json;";
  }
  if (row->status == EpisodeStatus::Recording) {
    if (out.status == EpisodeStatus::Recovered) {
      catalog.mark_recovered(out.uid, ended_ns, rel);
    } else {
      catalog.finish_episode(out.uid, EpisodeStatus::Recovered, ended_ns, rel);
      catalog.discard(out.uid);
    }
  }
}

RecoveryOutcome recover_staged(EpisodeStore& store, Catalog& catalog, EpisodeStore::Abandoned& a) {
  RecoveryOutcome out;
  out.uid = a.info ? a.info->uid : a.dir.filename().string();
  EpisodeRecord record;
  if (a.info) {
    record = *a.info;
  } else {
    record.uid = out.uid;
    record.session_uid = "ss-recovered";
    record.started_ns = realtime_now_ns();
  }
  TimeNs ended_ns = record.started_ns;
  try {
    if (!std::filesystem::exists(a.dir / kEpisodeFile)) {
      throw FormatError((a.dir / kEpisodeFile).string() +
                        ": never created (the process died while the episode was starting)");
    }
    recover_table_file(a.dir, out);
    ended_ns = last_sample_realtime(a.dir / kEpisodeFile, record.started_ns);
    out.note += " recovered every flushed row;";
  } catch (const FormatError& e) {
    // Nothing readable (killed before the first flush, or the file is gone):
    // the folder goes to the bin with its bytes, never silently deleted.
    out.status = EpisodeStatus::Discarded;
    out.note += " nothing recoverable: " + std::string(e.what()) + ";";
  }
  probe_video(a.dir, out);

  write_manifest(a.dir, build_manifest(a.dir, out.uid,
                                       std::string(episode_status_name(EpisodeStatus::Recovered))));
  out.folder = store.final_dir(record.session_uid, out.uid);
  durable_rename(a.dir, out.folder);
  settle_catalog_row(catalog, store, record, out, ended_ns);
  std::error_code ec;
  std::filesystem::remove(out.folder / ".lock", ec);
  return out;
}

}  // namespace

std::vector<RecoveryOutcome> recover_abandoned(EpisodeStore& store, Catalog& catalog) {
  std::vector<RecoveryOutcome> outcomes;
  for (auto& a : store.claim_abandoned()) {
    try {
      outcomes.push_back(recover_staged(store, catalog, a));
    } catch (const std::exception& e) {
      RecoveryOutcome failed;
      failed.uid = a.info ? a.info->uid : a.dir.filename().string();
      failed.folder = a.dir;
      failed.error = e.what();
      outcomes.push_back(std::move(failed));
    }
  }
  // Rows still "recording" whose folder already moved: the crash came after
  // the rename and before the catalog update.
  for (const auto& row : catalog.episodes_in_status(EpisodeStatus::Recording)) {
    if (std::filesystem::exists(store.root().staging_dir() / row.uid))
      continue;  // live or failed above
    const auto folder = store.final_dir(row.session_uid, row.uid);
    RecoveryOutcome out;
    out.uid = row.uid;
    out.folder = folder;
    try {
      if (!std::filesystem::exists(folder / kManifestFile)) {
        catalog.finish_episode(row.uid, EpisodeStatus::Recovered, row.started_ns, "");
        catalog.discard(row.uid);
        out.status = EpisodeStatus::Discarded;
        out.note = "no files were found for this episode; moved to the bin";
      } else {
        auto lock = FileLock::acquire(folder / ".lock", FileLock::Mode::TryOnly);
        if (!lock.held()) continue;  // its owner is finishing it right now
        const auto manifest = read_manifest(folder);
        const auto status = manifest.status == episode_status_name(EpisodeStatus::Complete)
                                ? EpisodeStatus::Complete
                                : EpisodeStatus::Recovered;
        catalog.finish_episode(row.uid, status,
                               last_sample_realtime(folder / kEpisodeFile, row.started_ns),
                               store.relative_to_root(folder).string());
        std::error_code ec;
        std::filesystem::remove(folder / ".lock", ec);
        out.status = status;
        out.note = "folder was in place; catalog updated";
      }
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    outcomes.push_back(std::move(out));
  }
  return outcomes;
}

}  // namespace seedumi
