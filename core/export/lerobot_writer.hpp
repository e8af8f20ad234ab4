#pragma once
// Streams a LeRobot dataset v3.0 (what lerobot's LeRobotDataset, and through
// it pi0.5 / openpi fine-tuning, reads):
//
//   meta/info.json                          codebase_version "v3.0", totals, templates, features
//   meta/stats.json                         per feature min max mean std count q01 q10 q50 q90 q99
//   meta/tasks.parquet                      task_index (int64), task (string; the pandas index)
//   meta/episodes/chunk-000/file-000.parquet  one row per episode (see below)
//   data/chunk-000/file-000.parquet         one row per frame, many episodes per file
//   videos/<key>/chunk-000/file-000.mp4     per camera, many episodes back to back
//
// Paths follow info.json's data_path "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
// and video_path "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
// (lerobot/datasets/utils.py). A file is closed and the next one started (file
// index + 1, chunk index + 1 after chunks_size files) at the first episode
// boundary where it has reached data_files_size_in_mb / video_files_size_in_mb
// (MiB, as LeRobot counts): episodes never straddle files.
//
// data/*.parquet columns: every vector feature as list<float32>, then
// timestamp (float32, = frame_index / fps), frame_index, episode_index, index
// (global, contiguous), task_index (int64). Video features are not columns.
//
// meta/episodes rows: episode_index, tasks, length, data/chunk_index,
// data/file_index, dataset_from_index, dataset_to_index (end exclusive), per
// video key videos/<key>/chunk_index, file_index, from_timestamp,
// to_timestamp (float64 s inside that mp4: frame k of the episode is at
// from_timestamp + k / fps exactly), stats/<feature>/<stat> for the vector and
// scalar features, meta/episodes/chunk_index, meta/episodes/file_index.
// "tasks" is list<string> (one task per episode here), as LeRobot writes it.
// Per-episode image stats (nested (3,1,1) lists) are left out: the Parquet
// writer has no nested-list type; meta/stats.json has them.
//
// Statistics (core/export/feature_stats.hpp): mean/std exact (Welford/Chan),
// min/max exact, quantiles from LeRobot's histogram scheme (5000 bins per
// dimension, re-binned as the range grows); images per channel in [0, 1],
// exact, shape (3, 1, 1), count = frames.
//
// Memory: one data row group, one open mp4 encoder per camera, fixed-size
// histograms; nothing grows with the number of episodes except the task list.
//
// Until close() returns, meta/info.json does not exist (and the Parquet files
// have no footer), so LeRobot refuses a half-written dataset.
//
// Appending (LeRobotOpenMode::Append, core/export/lerobot_existing.hpp): the
// dataset at root must be a complete v3.0 dataset whose info.json fps and
// features equal the layout's. Episode indices, global indices and task indices
// continue; the new episodes go into new data, meta/episodes and video files
// after the last existing ones (chunks_size and file sizes are taken from the
// existing info.json); meta/tasks.parquet, stats.json (merged with merge_stats)
// and info.json are rewritten whole, each by renaming a new file over the old
// one. No existing file is written into, so a caller that works on a
// hard-linked copy (StagedOutput's CopyOfExisting) leaves the original intact.
//
// Not thread-safe: one thread drives one writer.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/export/constant_rate_mp4_writer.hpp"

namespace seedumi::lerobot {

inline constexpr const char* kStateKey = "observation.state";
inline constexpr const char* kActionKey = "action";

// A float32 vector feature of shape [names.size()].
struct VectorFeature {
  std::string key;                 // "observation.state", "action", "observation.wrist_pose"
  std::vector<std::string> names;  // one per dimension (info.json "names")
};

// An RGB camera stored as H.264 mp4 (dtype "video", shape [height, width, 3]).
struct VideoFeature {
  std::string key;  // "observation.images.wrist"
  int height_px = 0;
  int width_px = 0;
};

struct LeRobotLayout {
  int fps = 30;
  std::string robot_type;  // info.json robot_type (null when empty)
  // Column order; must hold observation.state and action. Keys must not
  // contain '/' (LeRobot's rule) nor clash with the default columns.
  std::vector<VectorFeature> vectors;
  std::vector<VideoFeature> videos;
  // Tasks known up front get task_index 0, 1, ... in this order; begin_episode
  // appends new ones.
  std::vector<std::string> tasks;
  int chunks_size = 1000;            // files per chunk folder (DEFAULT_CHUNK_SIZE)
  int data_files_size_in_mb = 100;   // DEFAULT_DATA_FILE_SIZE_IN_MB
  int video_files_size_in_mb = 200;  // DEFAULT_VIDEO_FILE_SIZE_IN_MB
  Mp4EncoderSettings video_encoder;
  std::size_t data_row_group_rows = 10000;
};

// One frame: one span per layout.vectors entry and one RGB image
// (height*width*3 bytes, rows packed) per layout.videos entry, in layout order.
struct LeRobotFrame {
  std::vector<std::span<const float>> vectors;
  std::vector<std::span<const std::uint8_t>> images;
  // Must be frame_index / fps (within 1e-6 s): LeRobot stores synthetic
  // timestamps and checks them against the video within 1e-4 s. Resample real
  // times before export.
  double timestamp_s = 0.0;
};

enum class LeRobotOpenMode : std::uint8_t {
  Create = 1,  // root must not exist or be an empty folder
  Append,      // root holds a complete dataset; layout.tasks must be its tasks in index order
};

class LeRobotWriter {
 public:
  // Creates the dataset at `root`, which must not exist or be an empty folder.
  // ConfigError for an invalid layout (names the feature) or a non-empty root,
  // IoError when folders or files cannot be created. Append: FormatError when
  // root is not a complete v3.0 dataset, ConfigError when its fps, features or
  // task count differ from the layout's (naming which).
  LeRobotWriter(std::filesystem::path root, LeRobotLayout layout,
                LeRobotOpenMode mode = LeRobotOpenMode::Create);
  // Without close(): closes the files; the dataset has no meta/info.json.
  ~LeRobotWriter();
  LeRobotWriter(const LeRobotWriter&) = delete;
  LeRobotWriter& operator=(const LeRobotWriter&) = delete;

  // Starts an episode of `task` (registered if new). Returns its episode_index.
  // ConfigError when an episode is open or the task is empty.
  std::int64_t begin_episode(const std::string& task);
  void append_frame(const LeRobotFrame& frame);
  // For a layout whose vectors are exactly observation.state and action (any order).
  void append_frame(std::span<const float> state, std::span<const float> action,
                    std::span<const std::span<const std::uint8_t>> images, double timestamp_s);
  // Ends the open episode: writes its meta/episodes row and merges its stats.
  // ConfigError when no episode is open or it has no frames (it stays open).
  void end_episode();
  // Closes every file and writes meta/tasks.parquet, meta/stats.json and, last,
  // meta/info.json. ConfigError while an episode is open or when no episode was
  // written (appended). Idempotent once it succeeded.
  void close();

  const std::filesystem::path& root() const;
  const LeRobotLayout& layout() const;
  std::int64_t total_episodes() const;  // ended so far, those appended to included
  std::int64_t total_frames() const;    // in ended episodes
  std::int64_t total_tasks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi::lerobot
