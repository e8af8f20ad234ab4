// The LeRobot writer (core/export/lerobot_writer.hpp): the layout, data/ rows
// and videos/ frames, episodes and rolling files over by size. meta/ is
// written by lerobot_meta.cpp.
#include "core/export/lerobot_writer.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "core/errors.hpp"
#include "core/export/lerobot_writer_impl.hpp"

namespace seedumi::lerobot {

namespace {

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

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create folder " + quoted(dir) + ": " + ec.message());
}

}  // namespace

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

  m.define_episodes_schema();
  for (const auto& v : m.layout.vectors) {
    m.episode_stats.emplace_back(v.names.size());
    m.dataset_stats.emplace_back(v.names.size());
  }
  for (std::size_t i = 0; i < kScalarCount; ++i) {
    m.episode_stats.emplace_back(1);
    m.dataset_stats.emplace_back(1);
  }
  m.stats_batch.resize(m.episode_stats.size());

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
