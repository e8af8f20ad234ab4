// The LeRobot dataset's meta/ side (core/export/lerobot_writer_impl.hpp):
// info.json and its features, stats.json, tasks.parquet, the meta/episodes
// schema and rows, and what an appended dataset must match.
#include <fstream>

#include "core/errors.hpp"
#include "core/export/lerobot_existing.hpp"
#include "core/export/lerobot_writer_impl.hpp"

namespace seedumi::lerobot {

namespace {

// A file written under `staging` takes the place of `path` (of an appended
// dataset's old file too, which is never written into).
void rename_into_place(const fs::path& staging, const fs::path& path) {
  std::error_code ec;
  fs::rename(staging, path, ec);
  if (ec)
    throw IoError("cannot rename " + quoted(staging) + " to " + quoted(path) + ": " + ec.message());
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
  rename_into_place(staging, path);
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

}  // namespace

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

// meta/episodes columns, in LeRobot's order, with a guess of their bytes per
// row (uncompressed PLAIN) to roll files over by size.
void LeRobotWriter::Impl::define_episodes_schema() {
  auto episode_column = [&](const std::string& name, ColumnType type, std::int64_t bytes) {
    episodes_schema.push_back({name, type});
    episodes_row_bytes += bytes;
  };
  episode_column("episode_index", ColumnType::Int64, 8);
  episode_column("tasks", ColumnType::ListString, 64);
  episode_column("length", ColumnType::Int64, 8);
  episode_column("data/chunk_index", ColumnType::Int64, 8);
  episode_column("data/file_index", ColumnType::Int64, 8);
  episode_column("dataset_from_index", ColumnType::Int64, 8);
  episode_column("dataset_to_index", ColumnType::Int64, 8);
  for (const auto& v : layout.videos) {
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
  for (const auto& v : layout.vectors) stats_columns(v.key, v.names.size());
  for (const char* key : kScalarKeys) stats_columns(key, 1);
  episode_column("meta/episodes/chunk_index", ColumnType::Int64, 8);
  episode_column("meta/episodes/file_index", ColumnType::Int64, 8);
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
  rename_into_place(staging, path);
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

}  // namespace seedumi::lerobot
