#include "core/export/lerobot_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>

#include "core/errors.hpp"
#include "core/export/feature_stats.hpp"
#include "core/export/lerobot_existing.hpp"
#include "core/export/parquet_writer.hpp"

namespace seedumi::lerobot {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using parquet::ColumnSpec;
using parquet::ColumnType;
using parquet::ParquetWriter;
using parquet::Value;

namespace {

constexpr const char* kDataPath = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
constexpr const char* kVideoPath =
    "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4";
constexpr std::int64_t kMiB = 1024 * 1024;  // LeRobot's "MB" (get_file_size_in_mb)
// Rows are fed to the statistics in batches of this many frames: bounded memory.
constexpr std::size_t kStatsBatchFrames = 512;
// The columns every LeRobot dataset has, after the user's features (DEFAULT_FEATURES).
constexpr const char* kScalarKeys[] = {"timestamp", "frame_index", "episode_index", "index",
                                       "task_index"};
constexpr std::size_t kScalarCount = 5;

std::string quoted(const fs::path& path) {
  return "'" + path.string() + "'";
}

std::string chunk_file(int chunk_index, int file_index) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "chunk-%03d/file-%03d", chunk_index, file_index);
  return buffer;
}

// update_chunk_file_indices() in lerobot/datasets/utils.py.
void next_file(int& chunk_index, int& file_index, int chunks_size) {
  if (file_index == chunks_size - 1) {
    file_index = 0;
    ++chunk_index;
  } else {
    ++file_index;
  }
}

void write_text_file(const fs::path& path, const std::string& text) {
  const fs::path staging = path.string() + ".partial";
  {
    std::ofstream out(staging, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot create " + quoted(staging));
    out << text;
    out.flush();
    if (!out) throw IoError("cannot write " + quoted(staging));
  }
  std::error_code ec;
  fs::rename(staging, path, ec);
  if (ec)
    throw IoError("cannot rename " + quoted(staging) + " to " + quoted(path) + ": " + ec.message());
}

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create folder " + quoted(dir) + ": " + ec.message());
}

ordered_json json_list(const std::vector<double>& values) {
  ordered_json list = ordered_json::array();
  for (double v : values) list.push_back(v);
  return list;
}

// One feature's stats as stats.json keeps them; images get shape (C, 1, 1).
ordered_json stats_json(const StatsSummary& s, bool image) {
  auto shaped = [&](const std::vector<double>& values) {
    if (!image) return json_list(values);
    ordered_json outer = ordered_json::array();
    for (double v : values) outer.push_back(ordered_json::array({ordered_json::array({v})}));
    return outer;
  };
  ordered_json j = ordered_json::object();
  j["min"] = shaped(s.min);
  j["max"] = shaped(s.max);
  j["mean"] = shaped(s.mean);
  j["std"] = shaped(s.std);
  j["count"] = ordered_json::array({s.count});
  for (std::size_t q = 0; q < kQuantileCount; ++q) j[kQuantileKeys[q]] = shaped(s.quantiles[q]);
  return j;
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

}  // namespace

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

void LeRobotWriter::Impl::validate_layout() {
  const LeRobotLayout& l = layout;
  if (l.fps < 1) throw ConfigError("LeRobot dataset " + quoted(root) + ": fps must be >= 1");
  if (l.chunks_size < 1 || l.data_files_size_in_mb < 1 || l.video_files_size_in_mb < 1) {
    throw ConfigError(
        "LeRobot dataset " + quoted(root) +
        ": chunks_size, data_files_size_in_mb and video_files_size_in_mb must be >= 1");
  }
  if (l.data_row_group_rows < 1) throw ConfigError("data_row_group_rows must be >= 1");
  std::set<std::string> keys(std::begin(kScalarKeys), std::end(kScalarKeys));
  auto check_key = [&](const std::string& key) {
    if (key.empty() || key.find('/') != std::string::npos) {
      throw ConfigError("LeRobot feature '" + key + "': a key must be non-empty without '/'");
    }
    if (!keys.insert(key).second) {
      throw ConfigError("LeRobot feature '" + key + "' is declared twice or is a default column");
    }
  };
  bool has_state = false, has_action = false;
  for (const auto& v : l.vectors) {
    check_key(v.key);
    if (v.names.empty())
      throw ConfigError("LeRobot feature '" + v.key + "' has no dimension names");
    has_state = has_state || v.key == kStateKey;
    has_action = has_action || v.key == kActionKey;
  }
  if (!has_state || !has_action) {
    throw ConfigError(std::string("LeRobot layout needs the features '") + kStateKey + "' and '" +
                      kActionKey + "'");
  }
  for (const auto& v : l.videos) {
    check_key(v.key);
    if (v.width_px <= 0 || v.height_px <= 0 || v.width_px % 2 != 0 || v.height_px % 2 != 0) {
      throw ConfigError("LeRobot video feature '" + v.key + "': " + std::to_string(v.width_px) +
                        "x" + std::to_string(v.height_px) + " must be even and positive (yuv420p)");
    }
  }
}

ordered_json LeRobotWriter::Impl::features_json() const {
  ordered_json features = ordered_json::object();
  for (const auto& v : layout.vectors) {
    features[v.key] = {
        {"dtype", "float32"}, {"shape", ordered_json::array({v.names.size()})}, {"names", v.names}};
  }
  for (const auto& v : layout.videos) {
    ordered_json info = {{"video.height", v.height_px}, {"video.width", v.width_px},
                         {"video.codec", "h264"},       {"video.pix_fmt", "yuv420p"},
                         {"video.is_depth_map", false}, {"video.fps", layout.fps},
                         {"video.channels", 3},         {"has_audio", false}};
    features[v.key] = {{"dtype", "video"},
                       {"shape", ordered_json::array({v.height_px, v.width_px, 3})},
                       {"names", ordered_json::array({"height", "width", "channels"})},
                       {"info", info}};
  }
  for (const char* key : kScalarKeys) {
    features[key] = {{"dtype", std::string(key) == "timestamp" ? "float32" : "int64"},
                     {"shape", ordered_json::array({1})},
                     {"names", nullptr}};
  }
  return features;
}

// The "huggingface" footer entry HF datasets writes: datasets.Features of the
// columns, so Dataset.from_parquet restores the types without LeRobot's help.
std::string LeRobotWriter::Impl::huggingface_metadata() const {
  ordered_json features = ordered_json::object();
  for (const auto& v : layout.vectors) {
    features[v.key] = {{"feature", {{"dtype", "float32"}, {"_type", "Value"}}},
                       {"length", v.names.size()},
                       {"_type", "Sequence"}};
  }
  for (const char* key : kScalarKeys) {
    features[key] = {{"dtype", std::string(key) == "timestamp" ? "float32" : "int64"},
                     {"_type", "Value"}};
  }
  return ordered_json{{"info", {{"features", features}}}}.dump();
}

void LeRobotWriter::Impl::open_data_file() {
  data_path = root / "data" / (chunk_file(data_chunk, data_file) + ".parquet");
  make_dirs(data_path.parent_path());
  parquet::ParquetWriterOptions options;
  options.row_group_rows = layout.data_row_group_rows;
  options.key_value_metadata = {{"huggingface", huggingface_metadata()}};
  data = std::make_unique<ParquetWriter>(data_path, data_schema, options);
  data_rows_in_file = 0;
}

void LeRobotWriter::Impl::open_episodes_file() {
  const fs::path path =
      root / "meta" / "episodes" / (chunk_file(episodes_chunk, episodes_file) + ".parquet");
  make_dirs(path.parent_path());
  episodes = std::make_unique<ParquetWriter>(path, episodes_schema);
  episodes_rows_in_file = 0;
}

void LeRobotWriter::Impl::open_video_file(VideoState& v) {
  const fs::path path =
      root / "videos" / v.feature.key / (chunk_file(v.chunk_index, v.file_index) + ".mp4");
  make_dirs(path.parent_path());
  v.writer = std::make_unique<ConstantRateMp4Writer>(path, v.feature.width_px, v.feature.height_px,
                                                     layout.fps, layout.video_encoder);
  v.frames_in_file = 0;
}

std::int64_t LeRobotWriter::Impl::intern_task(const std::string& task) {
  if (task.empty())
    throw ConfigError("LeRobot dataset " + quoted(root) + ": a task must not be empty");
  const auto found = task_index_of.find(task);
  if (found != task_index_of.end()) return found->second;
  const auto index = static_cast<std::int64_t>(tasks.size());
  tasks.push_back(task);
  task_index_of.emplace(task, index);
  return index;
}

void LeRobotWriter::Impl::flush_stats_batch() {
  if (stats_batch_frames == 0) return;
  for (std::size_t i = 0; i < stats_batch.size(); ++i) {
    episode_stats[i].add_batch(stats_batch[i]);
    dataset_stats[i].add_batch(stats_batch[i]);
    stats_batch[i].clear();
  }
  stats_batch_frames = 0;
}

LeRobotWriter::LeRobotWriter(fs::path root, LeRobotLayout layout, LeRobotOpenMode mode)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.root = std::move(root);
  m.layout = std::move(layout);
  m.validate_layout();
  std::error_code ec;
  if (mode == LeRobotOpenMode::Create && fs::exists(m.root, ec) &&
      !(fs::is_directory(m.root, ec) && fs::is_empty(m.root, ec))) {
    throw ConfigError("LeRobot dataset folder " + quoted(m.root) +
                      " already exists and is not empty (open it in Append mode to add episodes)");
  }
  make_dirs(m.root / "meta");
  for (const auto& task : m.layout.tasks) m.intern_task(task);

  for (const auto& v : m.layout.vectors) {
    m.data_schema.push_back({v.key, ColumnType::ListFloat32});
    // Uncompressed PLAIN: 4 bytes per value and ~1 byte of levels.
    m.data_row_bytes += static_cast<std::int64_t>(v.names.size()) * 5;
  }
  m.data_schema.push_back({"timestamp", ColumnType::Float32});
  for (std::size_t i = 1; i < kScalarCount; ++i)
    m.data_schema.push_back({kScalarKeys[i], ColumnType::Int64});
  m.data_row_bytes += 4 + 8 * 4;

  auto episode_column = [&](const std::string& name, ColumnType type, std::int64_t bytes) {
    m.episodes_schema.push_back({name, type});
    m.episodes_row_bytes += bytes;
  };
  episode_column("episode_index", ColumnType::Int64, 8);
  episode_column("tasks", ColumnType::ListString, 64);
  episode_column("length", ColumnType::Int64, 8);
  episode_column("data/chunk_index", ColumnType::Int64, 8);
  episode_column("data/file_index", ColumnType::Int64, 8);
  episode_column("dataset_from_index", ColumnType::Int64, 8);
  episode_column("dataset_to_index", ColumnType::Int64, 8);
  for (const auto& v : m.layout.videos) {
    const std::string prefix = "videos/" + v.key + "/";
    episode_column(prefix + "chunk_index", ColumnType::Int64, 8);
    episode_column(prefix + "file_index", ColumnType::Int64, 8);
    episode_column(prefix + "from_timestamp", ColumnType::Float64, 8);
    episode_column(prefix + "to_timestamp", ColumnType::Float64, 8);
  }
  auto stats_columns = [&](const std::string& key, std::size_t dims) {
    const std::string prefix = "stats/" + key + "/";
    const auto bytes = static_cast<std::int64_t>(dims) * 9;
    for (const char* stat : {"min", "max", "mean", "std"}) {
      episode_column(prefix + stat, ColumnType::ListFloat64, bytes);
    }
    episode_column(prefix + "count", ColumnType::ListInt64, 9);
    for (const char* q : kQuantileKeys) episode_column(prefix + q, ColumnType::ListFloat64, bytes);
  };
  for (const auto& v : m.layout.vectors) {
    stats_columns(v.key, v.names.size());
    m.episode_stats.emplace_back(v.names.size());
    m.dataset_stats.emplace_back(v.names.size());
  }
  for (const char* key : kScalarKeys) {
    stats_columns(key, 1);
    m.episode_stats.emplace_back(1);
    m.dataset_stats.emplace_back(1);
  }
  m.stats_batch.resize(m.episode_stats.size());
  episode_column("meta/episodes/chunk_index", ColumnType::Int64, 8);
  episode_column("meta/episodes/file_index", ColumnType::Int64, 8);

  for (const auto& v : m.layout.videos) {
    VideoState state;
    state.feature = v;
    m.videos.push_back(std::move(state));
  }
  if (mode == LeRobotOpenMode::Append) m.continue_existing();
  m.open_data_file();
  m.open_episodes_file();
  for (auto& v : m.videos) m.open_video_file(v);
}

void LeRobotWriter::Impl::continue_existing() {
  const ExistingLeRobotDataset e = read_existing_lerobot(root);
  const std::string where = "cannot append to LeRobot dataset " + quoted(root) + ": ";
  if (e.fps != layout.fps)
    throw ConfigError(where + "it is " + std::to_string(e.fps) + " fps, the new episodes " +
                      std::to_string(layout.fps) + " fps");
  const ordered_json features = features_json();
  for (const auto& [key, feature] : features.items()) {
    if (!e.features.contains(key)) throw ConfigError(where + "it has no feature '" + key + "'");
    if (e.features.at(key) != feature)
      throw ConfigError(where + "feature '" + key + "' is " + e.features.at(key).dump() +
                        " there, " + feature.dump() + " here");
  }
  for (const auto& [key, feature] : e.features.items())
    if (!features.contains(key))
      throw ConfigError(where + "its feature '" + key + "' is not in the new episodes");
  if (e.total_tasks != static_cast<std::int64_t>(tasks.size()))
    throw ConfigError(where + "it has " + std::to_string(e.total_tasks) + " tasks, " +
                      std::to_string(tasks.size()) + " were given as its task list");
  layout.chunks_size = e.chunks_size;
  layout.data_files_size_in_mb = e.data_files_size_in_mb;
  layout.video_files_size_in_mb = e.video_files_size_in_mb;
  existing_episodes = total_episodes = e.total_episodes;
  total_frames = e.total_frames;
  prior_stats = e.stats;
  const ChunkFileIndex data_next = next_chunk_file(e.last_data, layout.chunks_size);
  data_chunk = data_next.chunk_index;
  data_file = data_next.file_index;
  const ChunkFileIndex episodes_next = next_chunk_file(e.last_episodes, layout.chunks_size);
  episodes_chunk = episodes_next.chunk_index;
  episodes_file = episodes_next.file_index;
  for (auto& v : videos) {
    const auto last = e.last_video.find(v.feature.key);
    const ChunkFileIndex next =
        next_chunk_file(last == e.last_video.end() ? std::nullopt : std::optional(last->second),
                        layout.chunks_size);
    v.chunk_index = next.chunk_index;
    v.file_index = next.file_index;
  }
}

StatsSummary LeRobotWriter::Impl::with_prior(const std::string& key,
                                             const StatsSummary& added) const {
  const auto prior = prior_stats.find(key);
  return prior == prior_stats.end() ? added : merge_stats(prior->second, added);
}

LeRobotWriter::~LeRobotWriter() = default;

std::int64_t LeRobotWriter::begin_episode(const std::string& task) {
  Impl& m = *impl_;
  if (m.closed) throw ConfigError("LeRobot dataset " + quoted(m.root) + " is closed");
  if (m.episode_index) {
    throw ConfigError("LeRobot dataset " + quoted(m.root) + ": episode " +
                      std::to_string(*m.episode_index) + " is still open");
  }
  const std::int64_t task_index = m.intern_task(task);
  // Roll files over at episode boundaries only, once they reached their size limit.
  if (m.data_rows_in_file > 0 && m.data_rows_in_file * m.data_row_bytes >=
                                     std::int64_t(m.layout.data_files_size_in_mb) * kMiB) {
    m.data->close();
    next_file(m.data_chunk, m.data_file, m.layout.chunks_size);
    m.open_data_file();
  }
  for (auto& v : m.videos) {
    if (v.frames_in_file > 0 &&
        v.writer->bytes_written() >= std::int64_t(m.layout.video_files_size_in_mb) * kMiB) {
      v.writer->finish();
      next_file(v.chunk_index, v.file_index, m.layout.chunks_size);
      m.open_video_file(v);
    }
    v.episode_first_frame = v.frames_in_file;
    v.episode_stats.reset();
  }
  m.episode_index = m.total_episodes;
  m.episode_task = task_index;
  m.episode_frames = 0;
  m.episode_from_index = m.total_frames;
  m.episode_data_chunk = m.data_chunk;
  m.episode_data_file = m.data_file;
  for (std::size_t i = 0; i < m.episode_stats.size(); ++i) {
    m.episode_stats[i] = RunningVectorStats(m.episode_stats[i].dims());
  }
  return *m.episode_index;
}

void LeRobotWriter::append_frame(const LeRobotFrame& frame) {
  Impl& m = *impl_;
  if (!m.episode_index) {
    throw ConfigError("LeRobot dataset " + quoted(m.root) + ": append_frame() outside an episode");
  }
  const LeRobotLayout& l = m.layout;
  if (frame.vectors.size() != l.vectors.size() || frame.images.size() != l.videos.size()) {
    throw ConfigError("LeRobot frame has " + std::to_string(frame.vectors.size()) +
                      " vectors and " + std::to_string(frame.images.size()) +
                      " images; the layout has " + std::to_string(l.vectors.size()) + " and " +
                      std::to_string(l.videos.size()));
  }
  for (std::size_t i = 0; i < l.vectors.size(); ++i) {
    if (frame.vectors[i].size() != l.vectors[i].names.size()) {
      throw ConfigError("LeRobot feature '" + l.vectors[i].key + "' takes " +
                        std::to_string(l.vectors[i].names.size()) + " values, got " +
                        std::to_string(frame.vectors[i].size()));
    }
  }
  for (std::size_t i = 0; i < l.videos.size(); ++i) {
    const auto expected = static_cast<std::size_t>(l.videos[i].width_px) *
                          static_cast<std::size_t>(l.videos[i].height_px) * 3;
    if (frame.images[i].size() != expected) {
      throw ConfigError("LeRobot video feature '" + l.videos[i].key + "' takes " +
                        std::to_string(l.videos[i].width_px) + "x" +
                        std::to_string(l.videos[i].height_px) + " RGB (" +
                        std::to_string(expected) + " bytes), got " +
                        std::to_string(frame.images[i].size()) + " bytes");
    }
  }
  const std::int64_t frame_index = m.episode_frames;
  const double expected_s = static_cast<double>(frame_index) / l.fps;
  if (!(std::abs(frame.timestamp_s - expected_s) <= 1e-6)) {
    throw ConfigError("LeRobot frame " + std::to_string(frame_index) + " of episode " +
                      std::to_string(*m.episode_index) + " has timestamp " +
                      std::to_string(frame.timestamp_s) + " s; LeRobot needs frame_index / fps = " +
                      std::to_string(expected_s) + " s (resample before export)");
  }

  // Video first: an encoder error leaves the data file without the row.
  for (std::size_t i = 0; i < m.videos.size(); ++i) {
    VideoState& v = m.videos[i];
    v.writer->write_rgb(frame.images[i], frame_index == 0 ? KeyFrame::Force : KeyFrame::Auto);
    ++v.frames_in_file;
    v.episode_stats.add_image(frame.images[i], v.feature.width_px, v.feature.height_px);
  }
  const std::int64_t global_index = m.total_frames + frame_index;
  const auto timestamp = static_cast<float>(expected_s);
  std::vector<Value> row;
  row.reserve(m.data_schema.size());
  for (std::size_t i = 0; i < l.vectors.size(); ++i) {
    row.emplace_back(std::vector<float>(frame.vectors[i].begin(), frame.vectors[i].end()));
    auto& batch = m.stats_batch[i];
    for (float x : frame.vectors[i]) batch.push_back(x);
  }
  row.emplace_back(timestamp);
  row.emplace_back(frame_index);
  row.emplace_back(*m.episode_index);
  row.emplace_back(global_index);
  row.emplace_back(m.episode_task);
  m.data->append_row(row);
  ++m.data_rows_in_file;
  const std::size_t s = l.vectors.size();
  m.stats_batch[s + 0].push_back(static_cast<double>(timestamp));
  m.stats_batch[s + 1].push_back(static_cast<double>(frame_index));
  m.stats_batch[s + 2].push_back(static_cast<double>(*m.episode_index));
  m.stats_batch[s + 3].push_back(static_cast<double>(global_index));
  m.stats_batch[s + 4].push_back(static_cast<double>(m.episode_task));
  if (++m.stats_batch_frames >= kStatsBatchFrames) m.flush_stats_batch();
  ++m.episode_frames;
}

void LeRobotWriter::append_frame(std::span<const float> state, std::span<const float> action,
                                 std::span<const std::span<const std::uint8_t>> images,
                                 double timestamp_s) {
  const LeRobotLayout& l = impl_->layout;
  if (l.vectors.size() != 2) {
    throw ConfigError("LeRobot layout has " + std::to_string(l.vectors.size()) +
                      " vector features; append_frame(state, action, ...) fills only two");
  }
  LeRobotFrame frame;
  for (const auto& v : l.vectors) frame.vectors.push_back(v.key == kStateKey ? state : action);
  frame.images.assign(images.begin(), images.end());
  frame.timestamp_s = timestamp_s;
  append_frame(frame);
}

std::vector<Value> LeRobotWriter::Impl::episode_row() {
  std::vector<Value> row;
  row.emplace_back(*episode_index);
  row.emplace_back(std::vector<std::string>{tasks[static_cast<std::size_t>(episode_task)]});
  row.emplace_back(episode_frames);
  row.emplace_back(std::int64_t{episode_data_chunk});
  row.emplace_back(std::int64_t{episode_data_file});
  row.emplace_back(episode_from_index);
  row.emplace_back(episode_from_index + episode_frames);
  const double fps = layout.fps;
  for (const auto& v : videos) {
    row.emplace_back(std::int64_t{v.chunk_index});
    row.emplace_back(std::int64_t{v.file_index});
    row.emplace_back(static_cast<double>(v.episode_first_frame) / fps);
    row.emplace_back(static_cast<double>(v.episode_first_frame + episode_frames) / fps);
  }
  for (const auto& stats : episode_stats) {
    const StatsSummary s = stats.summary();
    row.emplace_back(s.min);
    row.emplace_back(s.max);
    row.emplace_back(s.mean);
    row.emplace_back(s.std);
    row.emplace_back(std::vector<std::int64_t>{s.count});
    for (const auto& q : s.quantiles) row.emplace_back(q);
  }
  row.emplace_back(std::int64_t{episodes_chunk});
  row.emplace_back(std::int64_t{episodes_file});
  return row;
}

void LeRobotWriter::end_episode() {
  Impl& m = *impl_;
  if (!m.episode_index) {
    throw ConfigError("LeRobot dataset " + quoted(m.root) + ": end_episode() without an episode");
  }
  if (m.episode_frames == 0) {
    throw ConfigError("LeRobot episode " + std::to_string(*m.episode_index) +
                      " has no frames; LeRobot cannot load empty episodes");
  }
  m.flush_stats_batch();
  if (m.episodes_rows_in_file > 0 && m.episodes_rows_in_file * m.episodes_row_bytes >=
                                         std::int64_t(m.layout.data_files_size_in_mb) * kMiB) {
    m.episodes->close();
    next_file(m.episodes_chunk, m.episodes_file, m.layout.chunks_size);
    m.open_episodes_file();
  }
  m.episodes->append_row(m.episode_row());
  ++m.episodes_rows_in_file;
  for (auto& v : m.videos) v.dataset_stats.merge(v.episode_stats);
  m.total_frames += m.episode_frames;
  ++m.total_episodes;
  m.episode_index.reset();
}

void LeRobotWriter::Impl::write_tasks() {
  // pandas' to_parquet of DataFrame({"task_index": ...}, index=Index(tasks, name="task")):
  // LeRobot looks tasks up by the index (meta.tasks.loc[task], .iloc[i].name), so
  // the "pandas" footer entry must make "task" the index again on read.
  parquet::ParquetWriterOptions options;
  const ordered_json pandas = {{"index_columns", {"task"}},
                               {"column_indexes",
                                {{{"name", nullptr},
                                  {"field_name", nullptr},
                                  {"pandas_type", "unicode"},
                                  {"numpy_type", "object"},
                                  {"metadata", {{"encoding", "UTF-8"}}}}}},
                               {"columns",
                                {{{"name", "task_index"},
                                  {"field_name", "task_index"},
                                  {"pandas_type", "int64"},
                                  {"numpy_type", "int64"},
                                  {"metadata", nullptr}},
                                 {{"name", "task"},
                                  {"field_name", "task"},
                                  {"pandas_type", "unicode"},
                                  {"numpy_type", "object"},
                                  {"metadata", nullptr}}}},
                               {"creator", {{"library", "pyarrow"}, {"version", "14.0.0"}}},
                               {"pandas_version", "2.1.0"}};
  options.key_value_metadata = {{"pandas", pandas.dump()}};
  // A new file renamed over the old name: an appended dataset's old tasks.parquet is never
  // written into.
  const fs::path path = root / "meta" / "tasks.parquet";
  const fs::path staging = path.string() + ".partial";
  ParquetWriter writer(staging, {{"task_index", ColumnType::Int64}, {"task", ColumnType::String}},
                       options);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    writer.append_row({static_cast<std::int64_t>(i), tasks[i]});
  }
  writer.close();
  std::error_code ec;
  fs::rename(staging, path, ec);
  if (ec)
    throw IoError("cannot rename " + quoted(staging) + " to " + quoted(path) + ": " + ec.message());
}

void LeRobotWriter::Impl::write_stats() {
  ordered_json stats = ordered_json::object();
  for (std::size_t i = 0; i < layout.vectors.size(); ++i) {
    const std::string& key = layout.vectors[i].key;
    stats[key] = stats_json(with_prior(key, dataset_stats[i].summary()), false);
  }
  for (const auto& v : videos)
    stats[v.feature.key] = stats_json(with_prior(v.feature.key, v.dataset_stats.summary()), true);
  for (std::size_t i = 0; i < kScalarCount; ++i) {
    stats[kScalarKeys[i]] = stats_json(
        with_prior(kScalarKeys[i], dataset_stats[layout.vectors.size() + i].summary()), false);
  }
  write_text_file(root / "meta" / "stats.json", stats.dump(4));
}

void LeRobotWriter::Impl::write_info() {
  ordered_json info = ordered_json::object();
  info["codebase_version"] = "v3.0";
  info["robot_type"] =
      layout.robot_type.empty() ? ordered_json(nullptr) : ordered_json(layout.robot_type);
  info["total_episodes"] = total_episodes;
  info["total_frames"] = total_frames;
  info["total_tasks"] = tasks.size();
  info["chunks_size"] = layout.chunks_size;
  info["data_files_size_in_mb"] = layout.data_files_size_in_mb;
  info["video_files_size_in_mb"] = layout.video_files_size_in_mb;
  info["fps"] = layout.fps;
  info["splits"] = {{"train", "0:" + std::to_string(total_episodes)}};
  info["data_path"] = kDataPath;
  info["video_path"] = videos.empty() ? ordered_json(nullptr) : ordered_json(kVideoPath);
  info["features"] = features_json();
  write_text_file(root / "meta" / "info.json", info.dump(4));
}

void LeRobotWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  if (m.episode_index) {
    throw ConfigError("LeRobot dataset " + quoted(m.root) + ": episode " +
                      std::to_string(*m.episode_index) + " is still open; call end_episode()");
  }
  if (m.total_episodes == m.existing_episodes) {
    throw ConfigError(
        "LeRobot dataset " + quoted(m.root) +
        (m.existing_episodes == 0 ? " has no episodes" : ": no episode was appended"));
  }
  m.data->close();
  m.episodes->close();
  for (auto& v : m.videos) v.writer->finish();
  m.write_tasks();
  m.write_stats();
  m.write_info();  // last: its presence says the dataset is complete
  m.closed = true;
}

const fs::path& LeRobotWriter::root() const {
  return impl_->root;
}
const LeRobotLayout& LeRobotWriter::layout() const {
  return impl_->layout;
}
std::int64_t LeRobotWriter::total_episodes() const {
  return impl_->total_episodes;
}
std::int64_t LeRobotWriter::total_frames() const {
  return impl_->total_frames;
}
std::int64_t LeRobotWriter::total_tasks() const {
  return static_cast<std::int64_t>(impl_->tasks.size());
}

}  // namespace seedumi::lerobot
