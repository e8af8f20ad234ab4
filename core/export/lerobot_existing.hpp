#pragma once
// What LeRobotWriter needs to continue an existing LeRobot v3.0 dataset
// (LeRobotOpenMode::Append), read from its JSON metadata and its folders: the
// totals and file-size settings of meta/info.json, its features (compared whole
// with the new layout's), meta/stats.json per feature, and the last
// chunk-XXX/file-YYY used by data/, meta/episodes/ and each videos/<key>/.
// The appended episodes go into new files after those (next_chunk_file), so no
// existing file is ever written to. The Parquet tables are not read: the task
// list comes from the caller (the dataset's manifest), checked against
// info.json's total_tasks.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/export/feature_stats.hpp"

namespace seedumi::lerobot {

struct ChunkFileIndex {
  int chunk_index = 0;
  int file_index = 0;
};

struct ExistingLeRobotDataset {
  nlohmann::ordered_json features;  // info.json "features"
  int fps = 0;
  std::int64_t total_episodes = 0;
  std::int64_t total_frames = 0;
  std::int64_t total_tasks = 0;
  int chunks_size = 0;
  int data_files_size_in_mb = 0;
  int video_files_size_in_mb = 0;
  std::optional<ChunkFileIndex> last_data;           // data/chunk-*/file-*.parquet
  std::optional<ChunkFileIndex> last_episodes;       // meta/episodes/chunk-*/file-*.parquet
  std::map<std::string, ChunkFileIndex> last_video;  // per video key
  std::map<std::string, StatsSummary> stats;         // meta/stats.json, per feature
};

// FormatError naming the file and field when the dataset is not a complete
// LeRobot v3.0 dataset (no meta/info.json, another codebase_version, malformed
// stats, a feature without stats).
ExistingLeRobotDataset read_existing_lerobot(const std::filesystem::path& root);

// The file after `last` (update_chunk_file_indices in lerobot/datasets/utils.py);
// {0, 0} when there is none.
ChunkFileIndex next_chunk_file(const std::optional<ChunkFileIndex>& last, int chunks_size);

}  // namespace seedumi::lerobot
