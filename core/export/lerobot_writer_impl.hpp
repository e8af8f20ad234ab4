#pragma once
// Private to core/export/lerobot_*.cpp: the LeRobot writer's state, shared by
// the frame and file side (lerobot_writer.cpp: data/ and videos/, episodes,
// rolling files over) and the meta side (lerobot_meta.cpp: info.json,
// stats.json, tasks.parquet, the meta/episodes rows and schema, appending).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/export/constant_rate_mp4_writer.hpp"
#include "core/export/feature_stats.hpp"
#include "core/export/lerobot_writer.hpp"
#include "core/export/parquet_writer.hpp"

namespace seedumi::lerobot {

inline constexpr const char* kDataPath =
    "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
inline constexpr const char* kVideoPath =
    "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4";
inline constexpr std::int64_t kMiB = 1024 * 1024;  // LeRobot's "MB" (get_file_size_in_mb)
// Rows are fed to the statistics in batches of this many frames: bounded memory.
inline constexpr std::size_t kStatsBatchFrames = 512;
// The columns every LeRobot dataset has, after the user's features (DEFAULT_FEATURES).
inline constexpr const char* kScalarKeys[] = {"timestamp", "frame_index", "episode_index", "index",
                                              "task_index"};
inline constexpr std::size_t kScalarCount = 5;

inline std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

struct VideoState {
  VideoFeature feature;
  int chunk_index = 0;
  int file_index = 0;
  std::unique_ptr<ConstantRateMp4Writer> writer;
  std::int64_t frames_in_file = 0;
  std::int64_t episode_first_frame = 0;  // frame of the open episode's start in the file
  PixelStats episode_stats;
  PixelStats dataset_stats;
};

using nlohmann::ordered_json;
using parquet::ColumnSpec;
using parquet::ColumnType;
using parquet::ParquetWriter;
using parquet::Value;
namespace fs = std::filesystem;

struct LeRobotWriter::Impl {
  fs::path root;
  LeRobotLayout layout;
  std::vector<std::string> tasks;
  std::map<std::string, std::int64_t> task_index_of;

  // data/
  std::vector<ColumnSpec> data_schema;
  std::unique_ptr<ParquetWriter> data;
  fs::path data_path;
  int data_chunk = 0;
  int data_file = 0;
  std::int64_t data_rows_in_file = 0;
  std::int64_t data_row_bytes = 0;

  // meta/episodes/
  std::vector<ColumnSpec> episodes_schema;
  std::unique_ptr<ParquetWriter> episodes;
  int episodes_chunk = 0;
  int episodes_file = 0;
  std::int64_t episodes_rows_in_file = 0;
  std::int64_t episodes_row_bytes = 0;

  std::vector<VideoState> videos;

  // The open episode.
  std::optional<std::int64_t> episode_index;
  std::int64_t episode_task = 0;
  std::int64_t episode_frames = 0;
  std::int64_t episode_from_index = 0;
  int episode_data_chunk = 0;
  int episode_data_file = 0;

  // Statistics: one accumulator per vector feature, then the 5 scalars.
  std::vector<RunningVectorStats> episode_stats, dataset_stats;
  std::vector<std::vector<double>> stats_batch;  // pending rows per accumulator
  std::size_t stats_batch_frames = 0;

  std::int64_t total_episodes = 0;
  std::int64_t total_frames = 0;
  bool closed = false;

  // Append: what the dataset held before, and its meta/stats.json.
  std::int64_t existing_episodes = 0;
  std::map<std::string, StatsSummary> prior_stats;

  void validate_layout();
  void define_episodes_schema();
  void continue_existing();
  StatsSummary with_prior(const std::string& key, const StatsSummary& added) const;
  ordered_json features_json() const;
  std::string huggingface_metadata() const;
  void open_data_file();
  void open_episodes_file();
  void open_video_file(VideoState& v);
  void flush_stats_batch();
  std::int64_t intern_task(const std::string& task);
  std::vector<Value> episode_row();
  void write_tasks();
  void write_stats();
  void write_info();
};

}  // namespace seedumi::lerobot
