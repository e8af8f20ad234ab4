#pragma once
// Crash recovery. Finds staged episodes whose writer died (their lock can be
// taken), brings each to a valid closed state with everything that was
// flushed, moves it into place and marks it recovered in the catalog. Also
// settles catalog rows left "recording" by a crash after the folder moved.
#include <filesystem>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

struct RecoveredStream {
  std::string name;
  std::uint64_t rows = 0;
  TimeNs last_host_ns = -1;
};

struct RecoveryOutcome {
  std::string uid;
  std::filesystem::path folder;  // where the episode is now
  EpisodeStatus status = EpisodeStatus::Recovered;
  std::vector<RecoveredStream> streams;
  std::int64_t video_frames = -1;  // -1: no video file
  std::string note;                // what was done, in words
  std::string error;               // non-empty: this one could not be recovered now
};

std::vector<RecoveryOutcome> recover_abandoned(EpisodeStore& store, Catalog& catalog);

}  // namespace seedumi
