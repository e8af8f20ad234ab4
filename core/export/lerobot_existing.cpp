#include "core/export/lerobot_existing.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi::lerobot {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

std::string quoted(const fs::path& path) {
  return "'" + path.string() + "'";
}

// "chunk-012" -> 12, "file-003.mp4" -> 3; nullopt for any other name.
std::optional<int> index_of(const std::string& name, const std::string& prefix,
                            const std::string& suffix) {
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoi(digits);
}

// The highest chunk-XXX/file-YYY<suffix> under `dir`, if any.
std::optional<ChunkFileIndex> last_file(const fs::path& dir, const char* suffix) {
  std::optional<ChunkFileIndex> last;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return last;
  for (const auto& chunk : fs::directory_iterator(dir)) {
    const auto c = index_of(chunk.path().filename().string(), "chunk-", "");
    if (!c || !chunk.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(chunk.path())) {
      const auto f = index_of(file.path().filename().string(), "file-", suffix);
      if (!f || !file.is_regular_file()) continue;
      if (!last || *c > last->chunk_index || (*c == last->chunk_index && *f > last->file_index))
        last = ChunkFileIndex{*c, *f};
    }
  }
  return last;
}

// A stats.json value: a list of numbers, or for images (C, 1, 1) nested lists.
void flatten(const ordered_json& value, std::vector<double>& out) {
  if (value.is_array()) {
    for (const auto& v : value) flatten(v, out);
  } else if (value.is_number()) {
    out.push_back(value.get<double>());
  } else if (value.is_null()) {
    out.push_back(std::numeric_limits<double>::quiet_NaN());  // NaN as json dumps it
  } else {
    throw FormatError("not a number: " + value.dump());
  }
}

StatsSummary stats_of(const ordered_json& j) {
  StatsSummary s;
  const auto list = [&j](const char* key) {
    std::vector<double> out;
    flatten(j.at(key), out);
    return out;
  };
  s.min = list("min");
  s.max = list("max");
  s.mean = list("mean");
  s.std = list("std");
  for (std::size_t q = 0; q < kQuantileCount; ++q) s.quantiles[q] = list(kQuantileKeys[q]);
  const std::vector<double> count = list("count");
  if (count.size() != 1) throw FormatError("count is not one number");
  s.count = static_cast<std::int64_t>(count[0]);
  return s;
}

}  // namespace

ExistingLeRobotDataset read_existing_lerobot(const fs::path& root) {
  ExistingLeRobotDataset e;
  const fs::path info_path = root / "meta" / "info.json";
  const fs::path stats_path = root / "meta" / "stats.json";
  if (!fs::exists(info_path))
    throw FormatError(quoted(root) + " is not a complete LeRobot dataset: no meta/info.json");
  ordered_json info;
  try {
    info = ordered_json::parse(read_small_file(info_path));
    if (info.at("codebase_version") != "v3.0")
      throw FormatError(quoted(info_path) + ": codebase_version " +
                        info.at("codebase_version").dump() + ", this writer continues v3.0");
    e.features = info.at("features");
    e.fps = info.at("fps").get<int>();
    e.total_episodes = info.at("total_episodes").get<std::int64_t>();
    e.total_frames = info.at("total_frames").get<std::int64_t>();
    e.total_tasks = info.at("total_tasks").get<std::int64_t>();
    e.chunks_size = info.at("chunks_size").get<int>();
    e.data_files_size_in_mb = info.at("data_files_size_in_mb").get<int>();
    e.video_files_size_in_mb = info.at("video_files_size_in_mb").get<int>();
  } catch (const nlohmann::json::exception& x) {
    throw FormatError(quoted(info_path) + ": " + x.what());
  }
  if (e.chunks_size < 1) throw FormatError(quoted(info_path) + ": chunks_size must be >= 1");
  try {
    const ordered_json stats = ordered_json::parse(read_small_file(stats_path));
    for (const auto& [key, feature] : e.features.items()) {
      if (!stats.contains(key))
        throw FormatError(quoted(stats_path) + " has no statistics for feature '" + key + "'");
      try {
        e.stats.emplace(key, stats_of(stats.at(key)));
      } catch (const FormatError& x) {
        throw FormatError(quoted(stats_path) + ": feature '" + key + "': " + x.what());
      }
    }
  } catch (const nlohmann::json::exception& x) {
    throw FormatError(quoted(stats_path) + ": " + x.what());
  }
  e.last_data = last_file(root / "data", ".parquet");
  e.last_episodes = last_file(root / "meta" / "episodes", ".parquet");
  for (const auto& [key, feature] : e.features.items()) {
    if (feature.value("dtype", "") != "video") continue;
    if (const auto last = last_file(root / "videos" / key, ".mp4")) e.last_video[key] = *last;
  }
  return e;
}

ChunkFileIndex next_chunk_file(const std::optional<ChunkFileIndex>& last, int chunks_size) {
  if (!last) return {};
  ChunkFileIndex next = *last;
  if (next.file_index >= chunks_size - 1) {
    next.file_index = 0;
    ++next.chunk_index;
  } else {
    ++next.file_index;
  }
  return next;
}

}  // namespace seedumi::lerobot
