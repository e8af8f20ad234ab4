// The Parquet writer's files, read back by an independent reader: DuckDB (npm
// @duckdb/node-api, pinned in tests/core/parquet/package-lock.json), through
// tests/core/parquet/read_parquet.mjs. Values are compared exactly (bit for bit
// for floats), and the footer (schema, statistics, row groups, key/value
// metadata) through DuckDB's parquet_schema() / parquet_metadata().
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/export/parquet_writer.hpp"
#include "core/export/thrift_compact.hpp"

namespace seedumi::parquet {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kInstallHint =
    "the Parquet tests read files back with DuckDB from npm: install Node.js >= 20 (`node` on "
    "PATH) and run `npm ci` in " SEEDUMI_SOURCE_DIR "/tests/core/parquet";

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test_scratch" / "parquet" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ReadResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs the DuckDB reader script on `file`. Never skips: a missing node or npm
// module throws (the test fails) with the install instructions.
ReadResult run_reader(const fs::path& file) {
  const fs::path folder = fs::path(SEEDUMI_SOURCE_DIR) / "tests" / "core" / "parquet";
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    throw std::runtime_error(std::string("`node` is not runnable: ") + kInstallHint);
  }
  if (!fs::exists(folder / "node_modules" / "@duckdb" / "node-api" / "package.json")) {
    throw std::runtime_error(std::string("@duckdb/node-api is not installed: ") + kInstallHint);
  }
  const fs::path err_file = file.string() + ".reader-stderr";
  const std::string command = "node '" + (folder / "read_parquet.mjs").string() + "' '" +
                              file.string() + "' 2> '" + err_file.string() + "'";
  ReadResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run: " + command);
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = read_text(err_file);
  return result;
}

json read_back(const fs::path& file) {
  const ReadResult result = run_reader(file);
  if (result.exit_code != 0) {
    throw std::runtime_error("DuckDB could not read " + file.string() + " (exit " +
                             std::to_string(result.exit_code) + "): " + result.err);
  }
  return json::parse(result.out);
}

// --- exact comparison of the reader's strings with the values written -------

double parse_number(const json& actual) {
  const std::string text = actual.get<std::string>();
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: " << text;
  return value;
}

::testing::AssertionResult same_double(const json& actual, double expected) {
  if (!actual.is_string()) return ::testing::AssertionFailure() << "not a string: " << actual;
  const double got = parse_number(actual);
  if (std::isnan(expected)
          ? std::isnan(got)
          : std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(expected)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "read " << actual << ", wrote " << expected;
}

template <typename T>
::testing::AssertionResult same_value(const json& actual, const T& expected) {
  if constexpr (std::is_floating_point_v<T>) {
    return same_double(actual, static_cast<double>(expected));  // float -> double is exact
  } else if constexpr (std::is_same_v<T, bool>) {
    if (actual == json(expected)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "read " << actual << ", wrote " << expected;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (actual == json(expected)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "read " << actual << ", wrote \"" << expected << "\"";
  } else {
    if (actual == json(std::to_string(expected))) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "read " << actual << ", wrote " << expected;
  }
}

template <typename T>
::testing::AssertionResult same_list(const json& actual, const std::vector<T>& expected) {
  if (!actual.is_array() || actual.size() != expected.size()) {
    return ::testing::AssertionFailure()
           << "read " << actual << ", wrote " << expected.size() << " elements";
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    auto element = same_value(actual[i], expected[i]);
    if (!element) return element << " (element " << i << ")";
  }
  return ::testing::AssertionSuccess();
}

// --- a table with every column type and awkward values -------------------------

constexpr auto kInt64Min = std::numeric_limits<std::int64_t>::min();
constexpr auto kInt64Max = std::numeric_limits<std::int64_t>::max();
constexpr auto kInt32Min = std::numeric_limits<std::int32_t>::min();
constexpr auto kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr float kFloatInf = std::numeric_limits<float>::infinity();
constexpr double kDoubleInf = std::numeric_limits<double>::infinity();

struct Table {
  std::vector<std::int64_t> index;
  std::vector<std::int32_t> frame;
  std::vector<float> timestamp_s;
  std::vector<double> value;
  std::vector<bool> flag;
  std::vector<std::string> task;
  std::vector<std::vector<float>> state;
  std::vector<std::vector<double>> action;
  std::vector<std::vector<std::int64_t>> ids;
  std::vector<std::vector<std::string>> tags;  // list<string>, as LeRobot's episodes "tasks"

  std::size_t rows() const { return index.size(); }
};

std::vector<ColumnSpec> table_schema() {
  return {{"index", ColumnType::Int64},
          {"frame", ColumnType::Int32},
          {"timestamp", ColumnType::Float32},
          {"value", ColumnType::Float64},
          {"flag", ColumnType::Bool},
          {"task", ColumnType::String, /*required=*/true},
          {"observation.state", ColumnType::ListFloat32},
          {"action", ColumnType::ListFloat64},
          {"ids", ColumnType::ListInt64, /*required=*/true},
          {"tags", ColumnType::ListString}};
}

Table make_table(std::size_t rows) {
  const std::vector<std::string> tasks = {
      "pick up the cup",     "",    "抓取杯子 🤖", "señal über ß", "a",
      std::string(300, 'z'), "\x7f"};
  Table t;
  for (std::size_t i = 0; i < rows; ++i) {
    const auto k = static_cast<std::int64_t>(i);
    t.index.push_back(i == 1 ? kInt64Min : i == 2 ? kInt64Max : k * 3 - 7);
    t.frame.push_back(i == 3 ? kInt32Min : i == 4 ? kInt32Max : static_cast<std::int32_t>(k) - 50);
    float ts = static_cast<float>(k) / 30.0f;
    if (i == 5) ts = std::numeric_limits<float>::quiet_NaN();
    if (i == 6) ts = kFloatInf;
    if (i == 7) ts = -kFloatInf;
    if (i == 8) ts = -0.0f;
    if (i == 9) ts = std::numeric_limits<float>::denorm_min();
    if (i == 10) ts = std::numeric_limits<float>::max();
    t.timestamp_s.push_back(ts);
    double v = static_cast<double>(k) * 0.1 - 3.0;
    if (i == 11) v = std::numeric_limits<double>::quiet_NaN();
    if (i == 12) v = -kDoubleInf;
    if (i == 13) v = std::numeric_limits<double>::lowest();
    if (i == 14) v = std::numeric_limits<double>::denorm_min();
    t.value.push_back(v);
    t.flag.push_back(i % 3 == 0);
    t.task.push_back(tasks[i % tasks.size()] + (i % 2 == 0 ? std::to_string(i) : ""));
    std::vector<float> s(i % 5);  // 0..4 elements: empty lists included
    for (std::size_t j = 0; j < s.size(); ++j)
      s[j] = static_cast<float>(k) * 0.5f - static_cast<float>(j);
    if (i == 16) s = {std::numeric_limits<float>::quiet_NaN(), 1.0f};
    t.state.push_back(s);
    std::vector<double> a((i * 7) % 23);  // up to 22 elements: long RLE runs of levels
    for (std::size_t j = 0; j < a.size(); ++j)
      a[j] = static_cast<double>(k) / 7.0 + static_cast<double>(j);
    if (i == 17) a = {kDoubleInf, -0.0, std::numeric_limits<double>::quiet_NaN()};
    t.action.push_back(a);
    std::vector<std::int64_t> d(i % 3);
    for (std::size_t j = 0; j < d.size(); ++j) d[j] = k * 1000 + static_cast<std::int64_t>(j);
    if (i == 18) d = {kInt64Min, 0, kInt64Max};
    t.ids.push_back(d);
    std::vector<std::string> g(i % 4);  // 0..3 strings, empty ones and long ones included
    for (std::size_t j = 0; j < g.size(); ++j) g[j] = tasks[(i + j) % tasks.size()];
    t.tags.push_back(g);
  }
  return t;
}

template <typename T>
std::vector<T> slice(const std::vector<T>& v, std::size_t begin, std::size_t end) {
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(begin),
                        v.begin() + static_cast<std::ptrdiff_t>(end));
}

// Appends rows [0, batch_rows) as column batches of `batch` rows and the rest row by row.
void append_table(ParquetWriter& writer, const Table& t, std::size_t batch_rows,
                  std::size_t batch) {
  for (std::size_t begin = 0; begin < batch_rows; begin += batch) {
    const std::size_t end = std::min(batch_rows, begin + batch);
    writer.append_columns({slice(t.index, begin, end), slice(t.frame, begin, end),
                           slice(t.timestamp_s, begin, end), slice(t.value, begin, end),
                           slice(t.flag, begin, end), slice(t.task, begin, end),
                           slice(t.state, begin, end), slice(t.action, begin, end),
                           slice(t.ids, begin, end), slice(t.tags, begin, end)});
  }
  for (std::size_t i = batch_rows; i < t.rows(); ++i) {
    writer.append_row({t.index[i], t.frame[i], t.timestamp_s[i], t.value[i], bool(t.flag[i]),
                       t.task[i], t.state[i], t.action[i], t.ids[i], t.tags[i]});
  }
}

void expect_rows(const json& read, const Table& t) {
  ASSERT_EQ(read["rows"].size(), t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const json& row = read["rows"][i];
    ASSERT_EQ(row.size(), 10u);
    EXPECT_TRUE(same_value(row[0], t.index[i])) << "index, row " << i;
    EXPECT_TRUE(same_value(row[1], t.frame[i])) << "frame, row " << i;
    EXPECT_TRUE(same_value(row[2], t.timestamp_s[i])) << "timestamp, row " << i;
    EXPECT_TRUE(same_value(row[3], t.value[i])) << "value, row " << i;
    EXPECT_TRUE(same_value(row[4], bool(t.flag[i]))) << "flag, row " << i;
    EXPECT_TRUE(same_value(row[5], t.task[i])) << "task, row " << i;
    EXPECT_TRUE(same_list(row[6], t.state[i])) << "observation.state, row " << i;
    EXPECT_TRUE(same_list(row[7], t.action[i])) << "action, row " << i;
    EXPECT_TRUE(same_list(row[8], t.ids[i])) << "ids, row " << i;
    EXPECT_TRUE(same_list(row[9], t.tags[i])) << "tags, row " << i;
  }
}

// parquet_metadata() rows of one leaf column, by row group.
std::vector<json> chunks_of(const json& read, const std::string& path_in_schema) {
  std::vector<json> chunks;
  for (const auto& m : read["metadata"]) {
    if (m["path_in_schema"] == path_in_schema) chunks.push_back(m);
  }
  std::sort(chunks.begin(), chunks.end(), [](const json& a, const json& b) {
    return std::stoll(a["row_group_id"].get<std::string>()) <
           std::stoll(b["row_group_id"].get<std::string>());
  });
  return chunks;
}

const json* schema_element(const json& read, const std::string& name, std::size_t nth = 0) {
  for (const auto& s : read["schema"]) {
    if (s["name"] == name && nth-- == 0) return &s;
  }
  return nullptr;
}

TEST(ParquetWriter, EveryTypeRoundTripsThroughDuckDB) {
  const fs::path file = scratch_dir("types") / "all.parquet";
  const Table t = make_table(2500);
  ParquetWriterOptions options;
  options.row_group_rows = 1000;
  options.key_value_metadata = {{"huggingface", R"({"info": {"features": {}}})"},
                                {"seedumi.note", "ünïcode value"}};
  {
    ParquetWriter writer(file, table_schema(), options);
    append_table(writer, t, 1234, 617);  // batches cross the row group boundary
    EXPECT_EQ(writer.rows(), 2500);
    EXPECT_EQ(writer.row_groups_written(), 2u);
    writer.close();
    EXPECT_TRUE(writer.is_closed());
  }
  const json read = read_back(file);

  const std::vector<std::pair<std::string, std::string>> columns = {
      {"index", "BIGINT"},
      {"frame", "INTEGER"},
      {"timestamp", "FLOAT"},
      {"value", "DOUBLE"},
      {"flag", "BOOLEAN"},
      {"task", "VARCHAR"},
      {"observation.state", "FLOAT[]"},
      {"action", "DOUBLE[]"},
      {"ids", "BIGINT[]"},
      {"tags", "VARCHAR[]"}};
  ASSERT_EQ(read["columns"].size(), columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    EXPECT_EQ(read["columns"][c]["name"], columns[c].first);
    EXPECT_EQ(read["columns"][c]["type"], columns[c].second) << columns[c].first;
  }
  expect_rows(read, t);

  // Footer: the file, its row groups and key/value metadata.
  ASSERT_EQ(read["file"].size(), 1u);
  EXPECT_EQ(read["file"][0]["created_by"], "seedumi parquet writer");
  EXPECT_EQ(read["file"][0]["num_rows"], "2500");
  EXPECT_EQ(read["file"][0]["num_row_groups"], "3");
  const auto index_chunks = chunks_of(read, "index");
  ASSERT_EQ(index_chunks.size(), 3u);
  EXPECT_EQ(index_chunks[0]["row_group_num_rows"], "1000");
  EXPECT_EQ(index_chunks[1]["row_group_num_rows"], "1000");
  EXPECT_EQ(index_chunks[2]["row_group_num_rows"], "500");
  ASSERT_EQ(read["kv"].size(), 2u);
  EXPECT_EQ(read["kv"][0]["key"], "huggingface");
  EXPECT_EQ(read["kv"][0]["value"], options.key_value_metadata[0].second);
  EXPECT_EQ(read["kv"][1]["key"], "seedumi.note");
  EXPECT_EQ(read["kv"][1]["value"], "ünïcode value");

  // Schema: what pyarrow writes for the same Arrow types.
  const json* task = schema_element(read, "task");
  ASSERT_NE(task, nullptr);
  EXPECT_EQ((*task)["type"], "BYTE_ARRAY");
  EXPECT_EQ((*task)["repetition_type"], "REQUIRED");
  EXPECT_EQ((*task)["converted_type"], "UTF8");
  EXPECT_EQ((*task)["logical_type"], "StringType()");
  const json* state = schema_element(read, "observation.state");
  ASSERT_NE(state, nullptr);
  EXPECT_EQ((*state)["repetition_type"], "OPTIONAL");
  EXPECT_EQ((*state)["converted_type"], "LIST");
  EXPECT_EQ((*state)["logical_type"], "ListType()");
  EXPECT_EQ((*state)["num_children"], "1");
  const json* list = schema_element(read, "list");
  ASSERT_NE(list, nullptr);
  EXPECT_EQ((*list)["repetition_type"], "REPEATED");
  const json* element = schema_element(read, "element");
  ASSERT_NE(element, nullptr);
  EXPECT_EQ((*element)["type"], "FLOAT");
  EXPECT_EQ((*element)["repetition_type"], "OPTIONAL");
  const json* ids_element = schema_element(read, "element", 2);
  ASSERT_NE(ids_element, nullptr);
  EXPECT_EQ((*ids_element)["type"], "INT64");
  EXPECT_EQ((*ids_element)["repetition_type"], "REQUIRED");
  // list<string>: a LIST of UTF8 BYTE_ARRAY elements, as pyarrow writes list<string>.
  const json* tags = schema_element(read, "tags");
  ASSERT_NE(tags, nullptr);
  EXPECT_EQ((*tags)["repetition_type"], "OPTIONAL");
  EXPECT_EQ((*tags)["converted_type"], "LIST");
  EXPECT_EQ((*tags)["logical_type"], "ListType()");
  const json* tags_element = schema_element(read, "element", 3);
  ASSERT_NE(tags_element, nullptr);
  EXPECT_EQ((*tags_element)["type"], "BYTE_ARRAY");
  EXPECT_EQ((*tags_element)["repetition_type"], "OPTIONAL");
  EXPECT_EQ((*tags_element)["converted_type"], "UTF8");
  EXPECT_EQ((*tags_element)["logical_type"], "StringType()");
  const auto tags_chunks = chunks_of(read, "tags, list, element");
  ASSERT_EQ(tags_chunks.size(), 3u);
  std::size_t tag_levels = 0, empty_tag_lists = 0;
  for (std::size_t i = 0; i < 1000; ++i) {
    tag_levels += std::max<std::size_t>(1, t.tags[i].size());
    empty_tag_lists += t.tags[i].empty() ? 1 : 0;
  }
  EXPECT_EQ(tags_chunks[0]["num_values"], std::to_string(tag_levels));
  EXPECT_EQ(tags_chunks[0]["stats_null_count"], std::to_string(empty_tag_lists));
  EXPECT_EQ(tags_chunks[0]["stats_min_value"], "");
  const json* index = schema_element(read, "index");
  ASSERT_NE(index, nullptr);
  EXPECT_EQ((*index)["type"], "INT64");
  EXPECT_EQ((*index)["repetition_type"], "OPTIONAL");
  EXPECT_TRUE((*index)["converted_type"].is_null());
  EXPECT_TRUE((*index)["logical_type"].is_null());

  // Statistics of every row group: int64 (with INT64 min/max in group 0),
  // strings (byte order), list<float32> elements (NaN left out).
  const std::size_t group_rows[] = {0, 1000, 2000, 2500};
  const auto task_chunks = chunks_of(read, "task");
  const auto state_chunks = chunks_of(read, "observation.state, list, element");
  ASSERT_EQ(task_chunks.size(), 3u);
  ASSERT_EQ(state_chunks.size(), 3u);
  for (std::size_t g = 0; g < 3; ++g) {
    const std::size_t begin = group_rows[g];
    const std::size_t end = group_rows[g + 1];
    const auto idx = slice(t.index, begin, end);
    EXPECT_EQ(index_chunks[g]["stats_min_value"],
              std::to_string(*std::min_element(idx.begin(), idx.end())));
    EXPECT_EQ(index_chunks[g]["stats_max_value"],
              std::to_string(*std::max_element(idx.begin(), idx.end())));
    EXPECT_EQ(index_chunks[g]["stats_null_count"], "0");
    EXPECT_EQ(index_chunks[g]["num_values"], std::to_string(end - begin));
    const auto tasks = slice(t.task, begin, end);
    EXPECT_EQ(task_chunks[g]["stats_min_value"], *std::min_element(tasks.begin(), tasks.end()));
    EXPECT_EQ(task_chunks[g]["stats_max_value"], *std::max_element(tasks.begin(), tasks.end()));
    float lo = kFloatInf;
    float hi = -kFloatInf;
    std::size_t empty_lists = 0;
    std::size_t levels = 0;
    for (std::size_t i = begin; i < end; ++i) {
      empty_lists += t.state[i].empty() ? 1 : 0;
      levels += std::max<std::size_t>(1, t.state[i].size());
      for (float v : t.state[i]) {
        if (std::isnan(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    EXPECT_EQ(std::strtof(state_chunks[g]["stats_min_value"].get<std::string>().c_str(), nullptr),
              lo)
        << "group " << g;
    EXPECT_EQ(std::strtof(state_chunks[g]["stats_max_value"].get<std::string>().c_str(), nullptr),
              hi)
        << "group " << g;
    // As Arrow and DuckDB count them: an empty list is a level without a value.
    EXPECT_EQ(state_chunks[g]["stats_null_count"], std::to_string(empty_lists));
    EXPECT_EQ(state_chunks[g]["num_values"], std::to_string(levels));
  }
  EXPECT_EQ(index_chunks[0]["stats_min_value"], std::to_string(kInt64Min));
  EXPECT_EQ(index_chunks[0]["stats_max_value"], std::to_string(kInt64Max));
  EXPECT_EQ(index_chunks[0]["compression"], "UNCOMPRESSED");
}

TEST(ParquetWriter, SmallPagesAndByteLimitedRowGroupsReadBackTheSame) {
  const fs::path file = scratch_dir("small_pages") / "pages.parquet";
  const Table t = make_table(700);
  ParquetWriterOptions options;
  options.row_group_rows = 100000;
  options.row_group_bytes = 16 * 1024;  // row groups end by size here, not by count
  options.page_bytes = 100;             // many pages per column chunk
  ParquetWriter writer(file, table_schema(), options);
  append_table(writer, t, 500, 500);
  writer.close();
  EXPECT_GT(writer.row_groups_written(), 3u);
  const json read = read_back(file);
  expect_rows(read, t);
  const auto index_chunks = chunks_of(read, "index");
  EXPECT_EQ(index_chunks.size(), writer.row_groups_written());
  std::int64_t rows = 0;
  for (const auto& c : index_chunks) rows += std::stoll(c["row_group_num_rows"].get<std::string>());
  EXPECT_EQ(rows, 700);
}

TEST(ParquetWriter, LeRobotDataFileShape) {
  // data/chunk-000/file-000.parquet of LeRobot v3.0: two episodes of a 54-D robot.
  const fs::path file = scratch_dir("lerobot") / "file-000.parquet";
  constexpr std::size_t kDims = 54;
  constexpr double kFps = 30.0;
  const std::vector<ColumnSpec> schema = {{"observation.state", ColumnType::ListFloat32},
                                          {"action", ColumnType::ListFloat32},
                                          {"timestamp", ColumnType::Float32},
                                          {"frame_index", ColumnType::Int64},
                                          {"episode_index", ColumnType::Int64},
                                          {"index", ColumnType::Int64},
                                          {"task_index", ColumnType::Int64}};
  ParquetWriter writer(file, schema);
  std::int64_t global = 0;
  for (std::int64_t episode = 0; episode < 2; ++episode) {
    const std::size_t frames = episode == 0 ? 90 : 61;
    std::vector<std::vector<float>> state(frames, std::vector<float>(kDims));
    std::vector<std::vector<float>> action(frames, std::vector<float>(kDims));
    std::vector<float> timestamp_s(frames);
    std::vector<std::int64_t> frame_index(frames), episode_index(frames, episode), index(frames),
        task_index(frames, episode);
    for (std::size_t f = 0; f < frames; ++f) {
      for (std::size_t d = 0; d < kDims; ++d) {
        state[f][d] = static_cast<float>(std::sin(static_cast<double>(f * kDims + d)));
        action[f][d] = state[f][d] * 0.5f;
      }
      timestamp_s[f] = static_cast<float>(static_cast<double>(f) / kFps);
      frame_index[f] = static_cast<std::int64_t>(f);
      index[f] = global++;
    }
    writer.append_columns(
        {state, action, timestamp_s, frame_index, episode_index, index, task_index});
  }
  writer.close();
  const json read = read_back(file);
  ASSERT_EQ(read["rows"].size(), 151u);
  const json& last = read["rows"][150];
  EXPECT_EQ(last[0].size(), kDims);
  EXPECT_TRUE(same_value(last[0][53], static_cast<float>(std::sin(60.0 * kDims + 53.0))));
  EXPECT_TRUE(same_value(last[2], static_cast<float>(60.0 / kFps)));
  EXPECT_EQ(last[3], "60");
  EXPECT_EQ(last[4], "1");
  EXPECT_EQ(last[5], "150");
  EXPECT_EQ(read["columns"][0]["name"], "observation.state");
  EXPECT_EQ(read["columns"][0]["type"], "FLOAT[]");
}

TEST(ParquetWriter, EmptyFileHasSchemaAndNoRowGroups) {
  const fs::path file = scratch_dir("empty") / "empty.parquet";
  ParquetWriter writer(file, table_schema());
  writer.close();
  const json read = read_back(file);
  EXPECT_EQ(read["rows"].size(), 0u);
  EXPECT_EQ(read["columns"].size(), 10u);
  EXPECT_EQ(read["file"][0]["num_row_groups"], "0");
}

TEST(ThriftCompact, EncodesFieldHeadersListsAndStructsAsTheSpecSays) {
  thrift::CompactWriter out;
  out.field_i32(1, 1);        // delta 1, type I32 (5); zigzag(1) = 2
  out.field_i64(3, -1);       // delta 2, type I64 (6); zigzag(-1) = 1
  out.field_bool(4, true);    // the value lives in the type nibble
  out.field_binary(5, "ab");  // length varint, then bytes
  out.field_i32(30, 300);     // delta 25 > 15: type byte, zigzag id varint
  out.field_list_begin(31, thrift::CompactWriter::Type::I32, 15);  // size >= 15: 0xF5 + varint
  for (int i = 0; i < 15; ++i) out.element_i32(0);
  out.field_struct_begin(32);
  out.field_i32(1, -64);  // ids restart inside a struct; zigzag(-64) = 127
  out.struct_end();
  out.field_i16(33, 2);  // the outer id (32) is restored after the struct
  out.struct_end();
  const std::vector<unsigned char> expected = {
      0x15, 0x02, 0x26, 0x01, 0x11, 0x18, 0x02, 'a',  'b',  0x05, 0x3c, 0xd8, 0x04,
      0x19, 0xf5, 0x0f, 0,    0,    0,    0,    0,    0,    0,    0,    0,    0,
      0,    0,    0,    0,    0,    0x1c, 0x15, 0x7f, 0x00, 0x14, 0x04, 0x00};
  const std::string& bytes = out.bytes();
  EXPECT_EQ(std::vector<unsigned char>(bytes.begin(), bytes.end()), expected);
}

// --- errors ---------------------------------------------------------------------

template <typename E, typename F>
std::string message_of(F&& action) {
  try {
    action();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ParquetWriterErrors, WrongTypesAndLengthsNameTheFileAndColumn) {
  const fs::path file = scratch_dir("wrong_type") / "x.parquet";
  ParquetWriter writer(file,
                       {{"episode_index", ColumnType::Int64}, {"action", ColumnType::ListFloat32}});
  writer.append_row({std::int64_t{1}, std::vector<float>{1.0f}});

  std::string message = message_of<ConfigError>([&] {
    writer.append_columns(
        {std::vector<std::vector<float>>{{1.0f}}, std::vector<std::vector<float>>{{1.0f}}});
  });
  EXPECT_TRUE(contains(message, file.string())) << message;
  EXPECT_TRUE(contains(message, "'episode_index'")) << message;
  EXPECT_TRUE(contains(message, "list<float32>")) << message;

  message = message_of<ConfigError>([&] {
    writer.append_row({1, std::vector<float>{}});
  });  // int32
  EXPECT_TRUE(contains(message, "'episode_index'")) << message;
  EXPECT_TRUE(contains(message, "int32")) << message;

  message = message_of<ConfigError>([&] {
    writer.append_columns({std::vector<std::int64_t>{1, 2}, std::vector<std::vector<float>>{{}}});
  });
  EXPECT_TRUE(contains(message, file.string())) << message;
  EXPECT_TRUE(contains(message, "'action'")) << message;

  message = message_of<ConfigError>([&] { writer.append_row({std::int64_t{1}}); });
  EXPECT_TRUE(contains(message, file.string())) << message;

  // Rejected batches appended nothing.
  EXPECT_EQ(writer.rows(), 1);
  writer.close();
  EXPECT_THROW(writer.append_row({std::int64_t{2}, std::vector<float>{}}), ConfigError);
  const json read = read_back(file);
  ASSERT_EQ(read["rows"].size(), 1u);
  EXPECT_EQ(read["rows"][0][0], "1");
}

TEST(ParquetWriterErrors, InvalidSchemaIsAConfigError) {
  const fs::path dir = scratch_dir("schema");
  std::string message = message_of<ConfigError>([&] {
    ParquetWriter writer(dir / "dup.parquet",
                         {{"index", ColumnType::Int64}, {"index", ColumnType::Int32}});
  });
  EXPECT_TRUE(contains(message, "duplicate column 'index'")) << message;
  message = message_of<ConfigError>([&] { ParquetWriter writer(dir / "none.parquet", {}); });
  EXPECT_TRUE(contains(message, "none.parquet")) << message;
  ParquetWriterOptions options;
  options.row_group_rows = 0;
  EXPECT_THROW(ParquetWriter(dir / "zero.parquet", {{"a", ColumnType::Bool}}, options),
               ConfigError);
}

TEST(ParquetWriterErrors, UnwritablePathNamesIt) {
  const fs::path file = scratch_dir("unwritable") / "no-such-folder" / "x.parquet";
  const std::string message = message_of<IoError>([&] {
    ParquetWriter writer(file, {{"a", ColumnType::Int64}});
  });
  EXPECT_TRUE(contains(message, file.string())) << message;
}

TEST(ParquetWriterErrors, FullDiskMidwayThrowsAndLeavesNoValidFile) {
  // A file size limit stands in for a full disk; in a child, so the limit
  // never touches the test process.
  const fs::path file = scratch_dir("full") / "x.parquet";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing us
    const rlimit limit{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    int code = 10;
    {
      std::optional<ParquetWriter> writer;
      try {
        ParquetWriterOptions options;
        options.row_group_rows = 100;
        writer.emplace(file,
                       std::vector<ColumnSpec>{{"index", ColumnType::Int64},
                                               {"state", ColumnType::ListFloat32}},
                       options);
        for (std::int64_t i = 0; i < 100000; ++i)
          writer->append_row({i, std::vector<float>(8, 1.0f)});
        writer->close();
      } catch (const IoError& e) {
        code = contains(e.what(), file.string()) ? 0 : 11;
        if (code == 0 && writer) {
          try {  // a failed writer stays failed
            writer->close();
            code = 13;
          } catch (const IoError&) {
          }
        }
      } catch (...) {
        code = 12;
      }
    }
    _exit(code);  // the writer's destructor has run above and must not have thrown
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "10: no error, 11: message lacks the path, 12: wrong type, 13: closed after failing";
  ASSERT_TRUE(fs::exists(file));
  const ReadResult result = run_reader(file);
  EXPECT_NE(result.exit_code, 0) << "a partial file must not read as valid Parquet";
}

TEST(ParquetWriterErrors, DestructorWithoutCloseLeavesAFileNoReaderAccepts) {
  const fs::path file = scratch_dir("unclosed") / "x.parquet";
  {
    ParquetWriter writer(file, {{"index", ColumnType::Int64}});
    for (std::int64_t i = 0; i < 50; ++i) writer.append_row({i});
    writer.flush_row_group();  // the file holds a complete row group, but no footer
  }
  const std::string bytes = read_text(file);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 4), "PAR1");
  EXPECT_NE(bytes.substr(bytes.size() - 4), "PAR1");
  const ReadResult result = run_reader(file);
  EXPECT_NE(result.exit_code, 0);
}

TEST(ParquetWriterErrors, WriteFailureAfterOpenIsAnIoError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string message = message_of<IoError>([] {
    ParquetWriter writer("/dev/full", {{"a", ColumnType::Int64}});
  });
  EXPECT_TRUE(contains(message, "/dev/full")) << message;
  EXPECT_TRUE(contains(message, "write failed")) << message;
}

}  // namespace
}  // namespace seedumi::parquet
