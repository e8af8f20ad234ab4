#pragma once
// Episode folders on disk. An episode is written into staging/<uid>/ while a
// lock is held, and moved to episodes/<session>/<uid>/ by one rename when it
// stops; the staging folder of a process that died keeps its files for recovery.
#include <filesystem>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"
#include "core/storage/data_root.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi {

inline constexpr const char* kEpisodeFile = "episode.h5";
inline constexpr const char* kVideoFile = "fisheye.mp4";
inline constexpr const char* kStageFile = "stage.json";  // who the staged folder belongs to

struct StagedEpisode {
  std::string uid;
  std::string session_uid;
  std::filesystem::path dir;
  FileLock lock;
  std::filesystem::path episode_file() const { return dir / kEpisodeFile; }
  std::filesystem::path video_file() const { return dir / kVideoFile; }
};

class EpisodeStore {
 public:
  explicit EpisodeStore(DataRoot root);
  const DataRoot& root() const { return root_; }

  // Creates staging/<uid>/, takes its lock and writes stage.json: the catalog
  // record as it was at start, so recovery can rebuild a lost catalog row.
  StagedEpisode stage(const EpisodeRecord& record);
  // Writes the manifest and moves the folder into place; returns the final
  // folder. The lock stays held: call release() once the catalog says so too.
  std::filesystem::path commit(StagedEpisode& staged, const std::string& status);
  static void release(StagedEpisode& staged);
  std::filesystem::path final_dir(const std::string& session_uid, const std::string& uid) const;
  std::filesystem::path relative_to_root(const std::filesystem::path& path) const;

  // Staging folders whose owner is gone, each returned with its lock now held by the caller.
  struct Abandoned {
    std::filesystem::path dir;
    FileLock lock;
    std::optional<EpisodeRecord> info;  // empty when stage.json is missing or unreadable
  };
  std::vector<Abandoned> claim_abandoned() const;

 private:
  DataRoot root_;
};

EpisodeRecord read_stage_info(const std::filesystem::path& staging_dir);

}  // namespace seedumi
