// The LeRobot v3.0 writer's dataset, read back by independent readers:
// DuckDB (tests/core/parquet/read_parquet.mjs) for every Parquet file,
// Debian's python3 (tests/core/lerobot/check_meta.py) for info.json and
// stats.json, ffprobe / ffmpeg for the mp4 (frame count, every pts against
// from_timestamp + frame_index / fps, decoded pixels). A missing reader fails
// the test with an install hint; nothing is skipped.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/export/feature_stats.hpp"
#include "core/export/lerobot_writer.hpp"

namespace seedumi::lerobot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFps = 30;
constexpr int kSidePx = 32;
constexpr std::size_t kStateDims = 20;
constexpr std::size_t kActionDims = 26;
constexpr const char* kCamera = "observation.images.wrist";

constexpr const char* kNodeHint =
    "the LeRobot tests read Parquet back with DuckDB from npm: install Node.js >= 20 and run "
    "`npm ci` in " SEEDUMI_SOURCE_DIR "/tests/core/parquet";
constexpr const char* kPythonHint = "install python3 (Debian: apt-get install python3)";
constexpr const char* kFfmpegHint = "install ffprobe/ffmpeg (Debian: apt-get install ffmpeg)";

// Per process: ctest runs each test of a suite as its own process, in parallel.
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test_scratch" / "lerobot" /
                       (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CommandResult run(const std::string& command) {
  const fs::path err_file =
      fs::temp_directory_path() / ("lerobot-test-" + std::to_string(::getpid()));
  FILE* pipe = ::popen((command + " 2> " + shell_quote(err_file.string())).c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed: " + command);
  CommandResult result;
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::ostringstream ss;
  ss << in.rdbuf();
  result.err = ss.str();
  fs::remove(err_file);
  return result;
}

void require_tool(const std::string& probe, const char* hint) {
  if (std::system((probe + " > /dev/null 2>&1").c_str()) != 0) {
    throw std::runtime_error("`" + probe + "` failed: " + hint);
  }
}

json duckdb(const fs::path& file) {
  const fs::path folder = fs::path(SEEDUMI_SOURCE_DIR) / "tests" / "core" / "parquet";
  require_tool("node --version", kNodeHint);
  if (!fs::exists(folder / "node_modules" / "@duckdb" / "node-api" / "package.json")) {
    throw std::runtime_error(std::string("@duckdb/node-api is not installed: ") + kNodeHint);
  }
  const CommandResult r = run("node " + shell_quote((folder / "read_parquet.mjs").string()) + " " +
                              shell_quote(file.string()));
  if (r.exit_code != 0)
    throw std::runtime_error("DuckDB cannot read " + file.string() + ": " + r.err);
  return json::parse(r.out);
}

double num(const json& value) {
  return std::stod(value.get<std::string>());
}
std::int64_t integer(const json& value) {
  return std::stoll(value.get<std::string>());
}

// Column index by name in a read_parquet.mjs result.
std::size_t column(const json& table, const std::string& name) {
  const auto& columns = table["columns"];
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i]["name"] == name) return i;
  }
  throw std::runtime_error("no column " + name);
}
std::string column_type(const json& table, const std::string& name) {
  return table["columns"][column(table, name)]["type"].get<std::string>();
}

// LeRobot's histogram quantile (RunningQuantileStats) is the sample where the
// cumulative count reaches q * n, interpolated inside its bin: the
// ceil(q * n)-th smallest value, within a bin width (range / 5000).
double histogram_quantile_reference(std::vector<double> column, double q) {
  std::sort(column.begin(), column.end());
  const auto n = static_cast<double>(column.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n - 1e-9)));
  return column[std::min(rank, column.size()) - 1];
}

std::vector<double> dimension(const std::vector<double>& rows, std::size_t dims, std::size_t d) {
  std::vector<double> out;
  for (std::size_t i = d; i < rows.size(); i += dims) out.push_back(rows[i]);
  return out;
}

// --- deterministic test data ---------------------------------------------------

float state_value(std::int64_t global, std::size_t d) {
  return static_cast<float>(std::sin(0.1 * static_cast<double>(global) + static_cast<double>(d))) *
         static_cast<float>(d + 1);
}
float action_value(std::int64_t global, std::size_t d) {
  return static_cast<float>(global) * 0.25f - static_cast<float>(d);
}
// Smooth image: a gradient that moves with the frame, so H.264 keeps it close.
std::vector<std::uint8_t> image(std::int64_t global) {
  std::vector<std::uint8_t> rgb(kSidePx * kSidePx * 3);
  for (int y = 0; y < kSidePx; ++y) {
    for (int x = 0; x < kSidePx; ++x) {
      const auto i = static_cast<std::size_t>((y * kSidePx + x) * 3);
      rgb[i + 0] = static_cast<std::uint8_t>(40 + 4 * x + static_cast<int>(global));
      rgb[i + 1] = static_cast<std::uint8_t>(60 + 3 * y);
      rgb[i + 2] = static_cast<std::uint8_t>(200 - 2 * x - static_cast<int>(global));
    }
  }
  return rgb;
}

std::vector<std::string> names(const std::string& prefix, std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

LeRobotLayout test_layout(bool with_video) {
  LeRobotLayout layout;
  layout.fps = kFps;
  layout.robot_type = "seed_umi";
  layout.vectors = {{kStateKey, names("q", kStateDims)}, {kActionKey, names("a", kActionDims)}};
  if (with_video) layout.videos = {{kCamera, kSidePx, kSidePx}};
  layout.tasks = {"pick the cup"};
  return layout;
}

const std::vector<std::int64_t> kLengths = {5, 12, 8};
const std::vector<std::string> kTasks = {"pick the cup", "place the cup", "pick the cup"};

void write_dataset(const fs::path& root) {
  LeRobotWriter writer(root, test_layout(true));
  std::int64_t global = 0;
  for (std::size_t e = 0; e < kLengths.size(); ++e) {
    EXPECT_EQ(writer.begin_episode(kTasks[e]), static_cast<std::int64_t>(e));
    for (std::int64_t k = 0; k < kLengths[e]; ++k, ++global) {
      std::vector<float> state(kStateDims), action(kActionDims);
      for (std::size_t d = 0; d < kStateDims; ++d) state[d] = state_value(global, d);
      for (std::size_t d = 0; d < kActionDims; ++d) action[d] = action_value(global, d);
      const std::vector<std::uint8_t> rgb = image(global);
      const std::span<const std::uint8_t> images[] = {rgb};
      writer.append_frame(state, action, images, static_cast<double>(k) / kFps);
    }
    writer.end_episode();
  }
  writer.close();
  EXPECT_EQ(writer.total_episodes(), 3);
  EXPECT_EQ(writer.total_frames(), 25);
  EXPECT_EQ(writer.total_tasks(), 2);
}

class LeRobotDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(scratch_dir("three_episodes"));
    write_dataset(*root_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path* root_;
};
fs::path* LeRobotDataset::root_ = nullptr;

TEST_F(LeRobotDataset, DataParquetHasLeRobotColumnsAndContiguousIndices) {
  const json t = duckdb(*root_ / "data" / "chunk-000" / "file-000.parquet");
  const std::vector<std::string> expected_columns = {
      kStateKey, kActionKey, "timestamp", "frame_index", "episode_index", "index", "task_index"};
  ASSERT_EQ(t["columns"].size(), expected_columns.size());
  for (std::size_t i = 0; i < expected_columns.size(); ++i) {
    EXPECT_EQ(t["columns"][i]["name"], expected_columns[i]);
  }
  EXPECT_EQ(column_type(t, kStateKey), "FLOAT[]");
  EXPECT_EQ(column_type(t, kActionKey), "FLOAT[]");
  EXPECT_EQ(column_type(t, "timestamp"), "FLOAT");
  for (const char* key : {"frame_index", "episode_index", "index", "task_index"}) {
    EXPECT_EQ(column_type(t, key), "BIGINT") << key;
  }
  ASSERT_EQ(t["rows"].size(), 25u);
  std::int64_t global = 0;
  for (std::size_t e = 0; e < kLengths.size(); ++e) {
    for (std::int64_t k = 0; k < kLengths[e]; ++k, ++global) {
      const json& row = t["rows"][static_cast<std::size_t>(global)];
      EXPECT_EQ(integer(row[column(t, "index")]), global);
      EXPECT_EQ(integer(row[column(t, "frame_index")]), k);
      EXPECT_EQ(integer(row[column(t, "episode_index")]), static_cast<std::int64_t>(e));
      EXPECT_EQ(integer(row[column(t, "task_index")]), kTasks[e] == "pick the cup" ? 0 : 1);
      EXPECT_EQ(num(row[column(t, "timestamp")]),
                static_cast<double>(static_cast<float>(static_cast<double>(k) / kFps)));
      const json& state = row[column(t, kStateKey)];
      ASSERT_EQ(state.size(), kStateDims);
      for (std::size_t d = 0; d < kStateDims; ++d) {
        EXPECT_EQ(num(state[d]), static_cast<double>(state_value(global, d)));
      }
      const json& action = row[column(t, kActionKey)];
      ASSERT_EQ(action.size(), kActionDims);
      for (std::size_t d = 0; d < kActionDims; ++d) {
        EXPECT_EQ(num(action[d]), static_cast<double>(action_value(global, d)));
      }
    }
  }
  bool has_hf = false;
  for (const auto& kv : t["kv"]) has_hf = has_hf || kv["key"] == "huggingface";
  EXPECT_TRUE(has_hf);
}

TEST_F(LeRobotDataset, EpisodesParquetLocatesEveryEpisode) {
  const json t = duckdb(*root_ / "meta" / "episodes" / "chunk-000" / "file-000.parquet");
  const std::string v = std::string("videos/") + kCamera + "/";
  EXPECT_EQ(column_type(t, "episode_index"), "BIGINT");
  EXPECT_EQ(column_type(t, "length"), "BIGINT");
  EXPECT_EQ(column_type(t, "tasks"), "VARCHAR[]");  // list<string>, as LeRobot writes it
  EXPECT_EQ(column_type(t, "dataset_from_index"), "BIGINT");
  EXPECT_EQ(column_type(t, v + "from_timestamp"), "DOUBLE");
  EXPECT_EQ(column_type(t, "stats/observation.state/mean"), "DOUBLE[]");
  EXPECT_EQ(column_type(t, "stats/action/count"), "BIGINT[]");
  ASSERT_EQ(t["rows"].size(), 3u);
  std::int64_t from = 0;
  for (std::size_t e = 0; e < kLengths.size(); ++e) {
    const json& row = t["rows"][e];
    EXPECT_EQ(integer(row[column(t, "episode_index")]), static_cast<std::int64_t>(e));
    EXPECT_EQ(row[column(t, "tasks")], json::array({kTasks[e]}));  // list<string>
    EXPECT_EQ(integer(row[column(t, "length")]), kLengths[e]);
    EXPECT_EQ(integer(row[column(t, "data/chunk_index")]), 0);
    EXPECT_EQ(integer(row[column(t, "data/file_index")]), 0);
    EXPECT_EQ(integer(row[column(t, "dataset_from_index")]), from);
    EXPECT_EQ(integer(row[column(t, "dataset_to_index")]), from + kLengths[e]);
    EXPECT_EQ(integer(row[column(t, v + "chunk_index")]), 0);
    EXPECT_EQ(integer(row[column(t, v + "file_index")]), 0);
    EXPECT_DOUBLE_EQ(num(row[column(t, v + "from_timestamp")]), static_cast<double>(from) / kFps);
    EXPECT_DOUBLE_EQ(num(row[column(t, v + "to_timestamp")]),
                     static_cast<double>(from + kLengths[e]) / kFps);
    EXPECT_EQ(integer(row[column(t, "meta/episodes/chunk_index")]), 0);
    EXPECT_EQ(integer(row[column(t, "meta/episodes/file_index")]), 0);

    // Per-episode stats against a direct computation.
    std::vector<double> values;
    for (std::int64_t g = from; g < from + kLengths[e]; ++g) {
      for (std::size_t d = 0; d < kStateDims; ++d) values.push_back(state_value(g, d));
    }
    const StatsSummary exact = exact_vector_stats(values, kStateDims);
    const json& mean = row[column(t, "stats/observation.state/mean")];
    const json& minimum = row[column(t, "stats/observation.state/min")];
    const json& std_dev = row[column(t, "stats/observation.state/std")];
    const json& q50 = row[column(t, "stats/observation.state/q50")];
    ASSERT_EQ(mean.size(), kStateDims);
    for (std::size_t d = 0; d < kStateDims; ++d) {
      EXPECT_NEAR(num(mean[d]), exact.mean[d], 1e-12);
      EXPECT_EQ(num(minimum[d]), exact.min[d]);
      EXPECT_NEAR(num(std_dev[d]), exact.std[d], 1e-12);
      const double bin = (exact.max[d] - exact.min[d]) / 5000;
      EXPECT_NEAR(num(q50[d]), histogram_quantile_reference(dimension(values, kStateDims, d), 0.5),
                  2 * bin + 1e-12);
    }
    EXPECT_EQ(integer(row[column(t, "stats/observation.state/count")][0]), kLengths[e]);
    from += kLengths[e];
  }
}

TEST_F(LeRobotDataset, TasksParquetRestoresTaskAsPandasIndex) {
  const json t = duckdb(*root_ / "meta" / "tasks.parquet");
  ASSERT_EQ(t["columns"].size(), 2u);
  EXPECT_EQ(t["columns"][0]["name"], "task_index");
  EXPECT_EQ(column_type(t, "task_index"), "BIGINT");
  EXPECT_EQ(t["columns"][1]["name"], "task");
  EXPECT_EQ(column_type(t, "task"), "VARCHAR");
  ASSERT_EQ(t["rows"].size(), 2u);
  EXPECT_EQ(integer(t["rows"][0][0]), 0);
  EXPECT_EQ(t["rows"][0][1], "pick the cup");
  EXPECT_EQ(integer(t["rows"][1][0]), 1);
  EXPECT_EQ(t["rows"][1][1], "place the cup");
  bool index_is_task = false;
  for (const auto& kv : t["kv"]) {
    if (kv["key"] == "pandas") {
      index_is_task = json::parse(kv["value"].get<std::string>())["index_columns"] == json{"task"};
    }
  }
  EXPECT_TRUE(index_is_task) << t["kv"];
}

TEST_F(LeRobotDataset, InfoAndStatsPassPythonChecks) {
  require_tool("python3 --version", kPythonHint);
  const fs::path script =
      fs::path(SEEDUMI_SOURCE_DIR) / "tests" / "core" / "lerobot" / "check_meta.py";
  const CommandResult r =
      run("python3 " + shell_quote(script.string()) + " " + shell_quote(root_->string()));
  ASSERT_FALSE(r.out.empty()) << r.err;
  const json result = json::parse(r.out);
  EXPECT_EQ(r.exit_code, 0) << result["errors"].dump(2) << r.err;
  const json& info = result["info"];
  EXPECT_EQ(info["total_episodes"], 3);
  EXPECT_EQ(info["total_frames"], 25);
  EXPECT_EQ(info["total_tasks"], 2);
  EXPECT_EQ(info["fps"], kFps);
  EXPECT_EQ(info["chunks_size"], 1000);
  EXPECT_EQ(info["data_files_size_in_mb"], 100);
  EXPECT_EQ(info["video_files_size_in_mb"], 200);
  EXPECT_EQ(info["robot_type"], "seed_umi");
  EXPECT_EQ(info["features"][kStateKey]["shape"], json::array({kStateDims}));
  EXPECT_EQ(info["features"][kActionKey]["names"][25], "a25");
  EXPECT_EQ(info["features"][kCamera]["shape"], json::array({kSidePx, kSidePx, 3}));

  // Dataset stats against a direct computation over all frames.
  std::vector<double> actions;
  PixelStats pixels;
  for (std::int64_t g = 0; g < 25; ++g) {
    for (std::size_t d = 0; d < kActionDims; ++d) actions.push_back(action_value(g, d));
    pixels.add_image(image(g), kSidePx, kSidePx);
  }
  const StatsSummary exact = exact_vector_stats(actions, kActionDims);
  const json& stats = result["stats"];
  for (std::size_t d = 0; d < kActionDims; ++d) {
    EXPECT_NEAR(stats[kActionKey]["mean"][d].get<double>(), exact.mean[d], 1e-9);
    EXPECT_NEAR(stats[kActionKey]["std"][d].get<double>(), exact.std[d], 1e-9);
    EXPECT_EQ(stats[kActionKey]["max"][d].get<double>(), exact.max[d]);
    const double bin = (exact.max[d] - exact.min[d]) / 5000;
    EXPECT_NEAR(stats[kActionKey]["q99"][d].get<double>(),
                histogram_quantile_reference(dimension(actions, kActionDims, d), 0.99),
                2 * bin + 1e-12);
    EXPECT_NEAR(stats[kActionKey]["q10"][d].get<double>(),
                histogram_quantile_reference(dimension(actions, kActionDims, d), 0.10),
                2 * bin + 1e-12);
  }
  EXPECT_EQ(stats[kActionKey]["count"], json::array({25}));
  const StatsSummary image_stats = pixels.summary();
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(stats[kCamera]["mean"][c][0][0].get<double>(), image_stats.mean[c]);
    EXPECT_DOUBLE_EQ(stats[kCamera]["q50"][c][0][0].get<double>(), image_stats.quantiles[2][c]);
  }
  EXPECT_EQ(stats[kCamera]["count"], json::array({25}));
  EXPECT_EQ(stats["index"]["max"], json::array({24.0}));
}

TEST_F(LeRobotDataset, VideoFramesSitAtFromTimestampPlusFrameIndexOverFps) {
  require_tool("ffprobe -version", kFfmpegHint);
  const fs::path mp4 = *root_ / "videos" / kCamera / "chunk-000" / "file-000.mp4";
  const CommandResult probe =
      run("ffprobe -v error -select_streams v -show_entries "
          "stream=codec_name,pix_fmt,width,height:frame=pts_time -of json " +
          shell_quote(mp4.string()));
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const json j = json::parse(probe.out);
  EXPECT_EQ(j["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(j["streams"][0]["pix_fmt"], "yuv420p");
  EXPECT_EQ(j["streams"][0]["width"], kSidePx);
  const json& frames = j["frames"];
  ASSERT_EQ(frames.size(), 25u);
  std::int64_t from = 0;
  for (std::size_t e = 0; e < kLengths.size(); ++e) {
    const double from_timestamp = static_cast<double>(from) / kFps;
    for (std::int64_t k = 0; k < kLengths[e]; ++k) {
      const double pts =
          std::stod(frames[static_cast<std::size_t>(from + k)]["pts_time"].get<std::string>());
      EXPECT_NEAR(pts, from_timestamp + static_cast<double>(k) / kFps, 1e-4)
          << "episode " << e << " frame " << k;
    }
    from += kLengths[e];
  }

  // Decoded pixels (BT.601 limited range back to RGB) stay close to the input.
  require_tool("ffmpeg -version", kFfmpegHint);
  const CommandResult decoded =
      run("ffmpeg -v error -i " + shell_quote(mp4.string()) + " -f rawvideo -pix_fmt rgb24 -");
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const std::size_t frame_bytes = kSidePx * kSidePx * 3;
  ASSERT_EQ(decoded.out.size(), 25 * frame_bytes);
  for (std::int64_t g = 0; g < 25; ++g) {
    const std::vector<std::uint8_t> expected = image(g);
    double error = 0.0;
    for (std::size_t i = 0; i < frame_bytes; ++i) {
      error += std::abs(static_cast<double>(static_cast<unsigned char>(
                            decoded.out[static_cast<std::size_t>(g) * frame_bytes + i])) -
                        expected[i]);
    }
    EXPECT_LT(error / static_cast<double>(frame_bytes), 4.0) << "frame " << g;
  }
}

TEST(LeRobotWriter, DataFilesRollOverAtTheSizeLimitBetweenEpisodes) {
  const fs::path root = scratch_dir("rollover");
  LeRobotLayout layout = test_layout(false);
  layout.data_files_size_in_mb = 1;  // ~266 bytes per row: 1 MiB after ~3900 rows
  {
    LeRobotWriter writer(root, layout);
    const std::vector<float> state(kStateDims, 1.0f), action(kActionDims, 2.0f);
    for (int e = 0; e < 3; ++e) {
      writer.begin_episode("pick the cup");
      for (int k = 0; k < 2500; ++k)
        writer.append_frame(state, action, {}, static_cast<double>(k) / kFps);
      writer.end_episode();
    }
    writer.close();
  }
  const json first = duckdb(root / "data" / "chunk-000" / "file-000.parquet");
  const json second = duckdb(root / "data" / "chunk-000" / "file-001.parquet");
  EXPECT_EQ(first["rows"].size(), 5000u);  // episodes 0 and 1: the limit is checked before each
  EXPECT_EQ(second["rows"].size(), 2500u);
  EXPECT_EQ(integer(second["rows"][0][column(second, "index")]), 5000);
  const json episodes = duckdb(root / "meta" / "episodes" / "chunk-000" / "file-000.parquet");
  ASSERT_EQ(episodes["rows"].size(), 3u);
  EXPECT_EQ(integer(episodes["rows"][2][column(episodes, "data/file_index")]), 1);
  EXPECT_EQ(integer(episodes["rows"][2][column(episodes, "dataset_from_index")]), 5000);
  EXPECT_FALSE(fs::exists(root / "videos"));
}

TEST(LeRobotWriter, RejectsWhatLeRobotCannotLoad) {
  const fs::path root = scratch_dir("errors");
  LeRobotLayout bad = test_layout(true);
  bad.vectors.pop_back();  // no action
  EXPECT_THROW(LeRobotWriter(root, bad), ConfigError);
  bad = test_layout(true);
  bad.videos[0].width_px = 31;
  EXPECT_THROW(LeRobotWriter(root, bad), ConfigError);
  bad = test_layout(true);
  bad.vectors[0].key = "observation/state";
  EXPECT_THROW(LeRobotWriter(root, bad), ConfigError);

  LeRobotWriter writer(root, test_layout(true));
  EXPECT_THROW(writer.close(), ConfigError);  // no episodes
  writer.begin_episode("pick the cup");
  EXPECT_THROW(writer.begin_episode("again"), ConfigError);
  const std::vector<float> state(kStateDims), action(kActionDims), short_state(kStateDims - 1);
  const std::vector<std::uint8_t> rgb = image(0);
  const std::span<const std::uint8_t> images[] = {rgb};
  try {
    writer.append_frame(short_state, action, images, 0.0);
    ADD_FAILURE() << "short state accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(kStateKey), std::string::npos) << e.what();
  }
  EXPECT_THROW(writer.append_frame(state, action, images, 0.01), ConfigError);  // not 0 / fps
  EXPECT_THROW(writer.end_episode(), ConfigError);                              // no frames yet
  writer.append_frame(state, action, images, 0.0);
  EXPECT_THROW(writer.close(), ConfigError);  // episode open
  writer.end_episode();
  writer.close();
  EXPECT_TRUE(fs::exists(root / "meta" / "info.json"));
  EXPECT_THROW(LeRobotWriter(root, test_layout(true)), ConfigError);  // not empty
}

}  // namespace
}  // namespace seedumi::lerobot
