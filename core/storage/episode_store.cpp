#include "core/storage/episode_store.hpp"

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/storage/manifest.hpp"

namespace seedumi {

EpisodeStore::EpisodeStore(DataRoot root) : root_(std::move(root)) {
  root_.ensure_writable();
}

StagedEpisode EpisodeStore::stage(const EpisodeRecord& record) {
  StagedEpisode s;
  s.uid = record.uid;
  s.session_uid = record.session_uid;
  s.dir = root_.staging_dir() / record.uid;
  std::error_code ec;
  if (!std::filesystem::create_directory(s.dir, ec)) {
    throw IoError(s.dir.string() + ": cannot create staging folder" +
                  (ec ? ": " + ec.message() : std::string(" (it already exists)")));
  }
  s.lock = FileLock::acquire(s.dir / ".lock", FileLock::Mode::Wait);
  const nlohmann::json info{{"episode_uid", record.uid},
                            {"session_uid", record.session_uid},
                            {"kind", std::string(episode_kind_name(record.kind))},
                            {"task", record.task},
                            {"object", record.object},
                            {"operator", record.operator_name},
                            {"started_ns", record.started_ns},
                            {"notes", record.notes},
                            {"mapping_uid", record.mapping_uid}};
  write_file_atomically(s.dir / kStageFile, info.dump() + "\n");
  return s;
}

std::filesystem::path EpisodeStore::final_dir(const std::string& session_uid,
                                              const std::string& uid) const {
  return root_.episodes_dir() / session_uid / uid;
}

std::filesystem::path EpisodeStore::relative_to_root(const std::filesystem::path& path) const {
  return std::filesystem::relative(path, root_.path());
}

std::filesystem::path EpisodeStore::commit(StagedEpisode& staged, const std::string& status) {
  fsync_path(staged.episode_file());
  if (std::filesystem::exists(staged.video_file())) fsync_path(staged.video_file());
  write_manifest(staged.dir, build_manifest(staged.dir, staged.uid, status));
  const auto target = final_dir(staged.session_uid, staged.uid);
  if (std::filesystem::exists(target)) {
    throw IoError(target.string() + ": an episode folder with this uid already exists");
  }
  durable_rename(staged.dir, target);
  // The lock moved with the folder and stays held until release(): recovery
  // leaves a finished folder alone until its owner has updated the catalog.
  staged.dir = target;
  return target;
}

void EpisodeStore::release(StagedEpisode& staged) {
  std::error_code ec;
  std::filesystem::remove(staged.dir / ".lock", ec);
  staged.lock.release();
}

EpisodeRecord read_stage_info(const std::filesystem::path& staging_dir) {
  const auto path = staging_dir / kStageFile;
  try {
    const auto j = nlohmann::json::parse(read_small_file(path));
    EpisodeRecord r;
    r.uid = j.at("episode_uid").get<std::string>();
    r.session_uid = j.at("session_uid").get<std::string>();
    const auto kind = episode_kind_from_name(j.at("kind").get<std::string>());
    if (!kind) throw FormatError(path.string() + ": unknown episode kind");
    r.kind = *kind;
    r.task = j.at("task").get<std::string>();
    r.object = j.at("object").get<std::string>();
    r.operator_name = j.at("operator").get<std::string>();
    r.started_ns = j.at("started_ns").get<TimeNs>();
    r.notes = j.value("notes", "");
    r.mapping_uid = j.value("mapping_uid", "");
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path.string() + ": unreadable stage record: " + e.what());
  }
}

std::vector<EpisodeStore::Abandoned> EpisodeStore::claim_abandoned() const {
  std::vector<Abandoned> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(root_.staging_dir(), ec)) {
    if (!entry.is_directory()) continue;
    Abandoned a;
    a.dir = entry.path();
    try {
      a.lock = FileLock::acquire(a.dir / ".lock", FileLock::Mode::TryOnly);
    } catch (const IoError&) {
      continue;  // vanished between listing and locking: committed by its owner just now
    }
    if (!a.lock.held()) continue;  // its writer is alive
    if (!std::filesystem::exists(a.dir)) continue;
    try {
      a.info = read_stage_info(a.dir);
    } catch (const Error&) {
      a.info.reset();
    }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace seedumi
