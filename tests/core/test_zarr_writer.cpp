// ZarrReplayBufferWriter: what it writes is read back by Debian's python3-zarr
// (tests/core/zarr/read_zarr.py, reading the way diffusion_policy's ReplayBuffer
// does) and compared value for value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/export/zarr_writer.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, where apt puts python3-zarr
constexpr const char* kInstallHint = "apt-get install -y python3-zarr python3-numcodecs";
constexpr std::size_t kActionDims = 26;
constexpr std::size_t kStateDims = 20;
constexpr std::size_t kImageSide = 8;
constexpr std::size_t kImageBytes = kImageSide * kImageSide * 3;
constexpr int kZstdLevel = 3;
const std::vector<std::uint64_t> kFirstLengths{7, 12, 5};  // 24 steps: a multiple of 4, not 5/7/10
constexpr std::uint64_t kFourthLength = 9;

// Every value is a function of its global step, so any slice can be recomputed.
float action_value(std::uint64_t step, std::size_t j) {
  return std::sin(static_cast<float>(step) * 0.37f + static_cast<float>(j));
}
float state_value(std::uint64_t step, std::size_t j) {
  return static_cast<float>(step) * 100.0f - static_cast<float>(j) / 3.0f;
}
std::uint8_t image_value(std::uint64_t step, std::size_t i) {
  return static_cast<std::uint8_t>((step * 31 + i * 7) & 0xFFU);
}
std::int64_t timestamp_ns(std::uint64_t step) {
  return 1'700'000'000'000'000'000 + static_cast<std::int64_t>(step) * 33'333'333;
}
double timestamp_s(std::uint64_t step) {
  return 1.7e9 + static_cast<double>(step) / 30.0;
}

std::vector<ZarrArraySpec> specs() {
  return {
      {"action", ZarrDtype::Float32, {kActionDims}, 4, ZarrCompressor::zstd(kZstdLevel)},
      {"state", ZarrDtype::Float32, {kStateDims}, 10, ZarrCompressor::none()},
      {"camera0_rgb",
       ZarrDtype::UInt8,
       {kImageSide, kImageSide, 3},
       5,
       ZarrCompressor::zstd(kZstdLevel)},
      {"timestamp_ns", ZarrDtype::Int64, {}, 7, ZarrCompressor::zstd(1)},
      {"timestamp", ZarrDtype::Float64, {}, 7, ZarrCompressor::none()},
  };
}

// Appends one episode the way an exporter streams: numeric rows in one call,
// images one frame at a time.
void append_episode(ZarrReplayBufferWriter& writer, std::uint64_t first_step,
                    std::uint64_t length) {
  std::vector<float> action;
  std::vector<float> state;
  std::vector<std::int64_t> t_ns;
  std::vector<double> t_s;
  for (std::uint64_t s = first_step; s < first_step + length; ++s) {
    for (std::size_t j = 0; j < kActionDims; ++j) action.push_back(action_value(s, j));
    for (std::size_t j = 0; j < kStateDims; ++j) state.push_back(state_value(s, j));
    t_ns.push_back(timestamp_ns(s));
    t_s.push_back(timestamp_s(s));
    std::vector<std::uint8_t> frame(kImageBytes);
    for (std::size_t i = 0; i < kImageBytes; ++i) frame[i] = image_value(s, i);
    writer.append_rows("camera0_rgb", std::span<const std::uint8_t>(frame));
  }
  writer.append_rows("action", std::span<const float>(action));
  writer.append_rows("state", std::span<const float>(state));
  writer.append_rows("timestamp_ns", std::span<const std::int64_t>(t_ns));
  writer.append_rows("timestamp", std::span<const double>(t_s));
  writer.end_episode();
}

void write_dataset(const fs::path& root, ZarrStoreKind kind) {
  ZarrReplayBufferWriter writer(root, kind);
  for (const auto& spec : specs()) writer.define_array(spec);
  std::uint64_t step = 0;
  for (const auto length : kFirstLengths) {
    append_episode(writer, step, length);
    step += length;
  }
  writer.close();
}

// Runs the reader; a missing python3-zarr is a failure with the install hint.
json read_back(const fs::path& root, const std::string& mode = "full") {
  const std::string script = std::string(SEEDUMI_SOURCE_DIR) + "/tests/core/zarr/read_zarr.py";
  const std::string command =
      std::string(kPython) + " '" + script + "' '" + root.string() + "' " + mode + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << command;
    return {};
  }
  std::string output;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
  const int status = ::pclose(pipe);
  json j = json::parse(output, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    ADD_FAILURE() << command << " (status " << status << ") printed no JSON:\n"
                  << output << "\nIf " << kPython << " lacks zarr: " << kInstallHint;
    return {};
  }
  if (j.contains("error")) {
    ADD_FAILURE() << kPython << " cannot read zarr: " << j["error"].get<std::string>()
                  << "\nInstall: " << kInstallHint;
    return {};
  }
  EXPECT_EQ(status, 0) << output;
  return j;
}

std::vector<std::uint64_t> prefix_ends(const std::vector<std::uint64_t>& lengths) {
  std::vector<std::uint64_t> ends;
  std::uint64_t total = 0;
  for (const auto l : lengths) ends.push_back(total += l);
  return ends;
}

void expect_metadata(const json& a, const std::string& key, const std::string& dtype,
                     const std::vector<std::uint64_t>& shape,
                     const std::vector<std::uint64_t>& chunks, const json& compressor) {
  SCOPED_TRACE("data/" + key);
  EXPECT_EQ(a.at("dtype"), dtype);
  EXPECT_EQ(a.at("shape").get<std::vector<std::uint64_t>>(), shape);
  EXPECT_EQ(a.at("chunks").get<std::vector<std::uint64_t>>(), chunks);
  EXPECT_EQ(a.at("compressor"), compressor);
  EXPECT_EQ(a.at("order"), "C");
  EXPECT_TRUE(a.at("filters").is_null());
  EXPECT_EQ(a.at("covers_episode_ends"), true);
  const std::uint64_t chunk_count = (shape[0] + chunks[0] - 1) / chunks[0];
  EXPECT_EQ(a.at("chunk_count"), chunk_count);  // the trailing partial chunk is stored too
  if (!compressor.is_null()) {
    EXPECT_EQ(a.at("zstd_content_size"), true);
  }
}

// Checks every stored value of every array against the generators.
void expect_dataset(const json& j, const std::vector<std::uint64_t>& lengths) {
  ASSERT_TRUE(j.is_object());
  const auto ends = prefix_ends(lengths);
  const std::uint64_t steps = ends.back();
  const json zstd = {{"id", "zstd"}, {"level", kZstdLevel}};
  const json& e = j.at("episode_ends");
  EXPECT_EQ(e.at("dtype"), "<i8");
  EXPECT_TRUE(e.at("compressor").is_null());
  EXPECT_EQ(e.at("values").get<std::vector<std::uint64_t>>(), ends);

  const json& data = j.at("data");
  ASSERT_EQ(data.size(), 5U) << data.dump();
  expect_metadata(data.at("action"), "action", "<f4", {steps, kActionDims}, {4, kActionDims}, zstd);
  expect_metadata(data.at("state"), "state", "<f4", {steps, kStateDims}, {10, kStateDims}, nullptr);
  expect_metadata(data.at("camera0_rgb"), "camera0_rgb", "|u1", {steps, kImageSide, kImageSide, 3},
                  {5, kImageSide, kImageSide, 3}, zstd);
  expect_metadata(data.at("timestamp_ns"), "timestamp_ns", "<i8", {steps}, {7},
                  json{{"id", "zstd"}, {"level", 1}});
  expect_metadata(data.at("timestamp"), "timestamp", "<f8", {steps}, {7}, nullptr);

  const auto action = data.at("action").at("values").get<std::vector<double>>();
  const auto state = data.at("state").at("values").get<std::vector<double>>();
  const auto image = data.at("camera0_rgb").at("values").get<std::vector<int>>();
  const auto t_ns = data.at("timestamp_ns").at("values").get<std::vector<std::int64_t>>();
  const auto t_s = data.at("timestamp").at("values").get<std::vector<double>>();
  ASSERT_EQ(action.size(), steps * kActionDims);
  ASSERT_EQ(state.size(), steps * kStateDims);
  ASSERT_EQ(image.size(), steps * kImageBytes);
  ASSERT_EQ(t_ns.size(), steps);
  ASSERT_EQ(t_s.size(), steps);
  std::size_t mismatches = 0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    for (std::size_t k = 0; k < kActionDims; ++k) {
      mismatches += static_cast<float>(action[s * kActionDims + k]) != action_value(s, k);
    }
    for (std::size_t k = 0; k < kStateDims; ++k) {
      mismatches += static_cast<float>(state[s * kStateDims + k]) != state_value(s, k);
    }
    for (std::size_t i = 0; i < kImageBytes; ++i) {
      mismatches += image[s * kImageBytes + i] != image_value(s, i);
    }
    mismatches += t_ns[s] != timestamp_ns(s);
    mismatches += t_s[s] != timestamp_s(s);
  }
  EXPECT_EQ(mismatches, 0U);
  EXPECT_EQ(j.at("memory_copy_equal"), true);
}

TEST(ZarrWriter, DirectoryStoreReadsBackExactly) {
  test::TempDir dir("zarr-dir");
  const fs::path root = dir / "replay.zarr";
  write_dataset(root, ZarrStoreKind::Directory);
  const json j = read_back(root);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("store"), "DirectoryStore");
  expect_dataset(j, kFirstLengths);
}

TEST(ZarrWriter, ZipStoreReadsBackExactly) {
  test::TempDir dir("zarr-zip");
  const fs::path root = dir / "replay.zarr.zip";
  write_dataset(root, ZarrStoreKind::Zip);
  EXPECT_FALSE(fs::exists(root.string() + ".tmp"));
  const json j = read_back(root);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("store"), "ZipStore");
  EXPECT_EQ(j.at("zip_all_stored"), true);
  EXPECT_EQ(j.at("zip_crc_ok"), true);
  expect_dataset(j, kFirstLengths);
}

TEST(ZarrWriter, AppendsAFourthEpisodeToADirectoryStore) {
  test::TempDir dir("zarr-append");
  const fs::path root = dir / "replay.zarr";
  write_dataset(root, ZarrStoreKind::Directory);
  {
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Directory, {ZarrOpenMode::Append});
    EXPECT_EQ(writer.episode_count(), 3U);
    EXPECT_EQ(writer.total_steps(), 24U);
    for (const auto& spec : specs()) writer.define_array(spec);
    append_episode(writer, 24, kFourthLength);
    writer.close();
    EXPECT_EQ(writer.total_steps(), 33U);
  }
  auto lengths = kFirstLengths;
  lengths.push_back(kFourthLength);
  const json j = read_back(root);
  ASSERT_FALSE(j.is_null());
  expect_dataset(j, lengths);
}

TEST(ZarrWriter, MismatchedAppendNamesTheKeyAndLeavesTheDatasetAlone) {
  test::TempDir dir("zarr-mismatch");
  const fs::path root = dir / "replay.zarr";
  write_dataset(root, ZarrStoreKind::Directory);
  const auto expect_refused = [&](ZarrArraySpec changed, const std::string& why) {
    SCOPED_TRACE(why);
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Directory, {ZarrOpenMode::Append});
    for (auto spec : specs()) {
      if (spec.key != changed.key) {
        writer.define_array(spec);
        continue;
      }
      try {
        writer.define_array(changed);
        ADD_FAILURE() << "define_array accepted a mismatched " << changed.key;
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("data/" + changed.key), std::string::npos) << e.what();
      }
    }
  };
  expect_refused({"state", ZarrDtype::Float32, {21}, 10, ZarrCompressor::none()}, "row shape");
  expect_refused({"camera0_rgb", ZarrDtype::UInt8, {8, 8, 3}, 1, ZarrCompressor::zstd(kZstdLevel)},
                 "rows per chunk");
  expect_refused({"action", ZarrDtype::Float64, {kActionDims}, 4, ZarrCompressor::zstd(kZstdLevel)},
                 "dtype");
  expect_refused({"timestamp", ZarrDtype::Float64, {}, 7, ZarrCompressor::zstd(kZstdLevel)},
                 "compressor");
  {
    // A key the dataset lacks would have no rows for the 24 steps already there.
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Directory, {ZarrOpenMode::Append});
    try {
      writer.define_array({"gripper", ZarrDtype::Float32, {1}, 4, ZarrCompressor::none()});
      ADD_FAILURE() << "a new key was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("data/gripper"), std::string::npos) << e.what();
    }
  }
  {
    // Forgetting an existing key is caught before any row is written.
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Directory, {ZarrOpenMode::Append});
    for (const auto& spec : specs()) {
      if (spec.key != "state") writer.define_array(spec);
    }
    const std::vector<float> action(kActionDims, 0.0f);
    try {
      writer.append_rows("action", std::span<const float>(action));
      ADD_FAILURE() << "appending with data/state undefined was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("data/state"), std::string::npos) << e.what();
    }
  }
  const json j = read_back(root);
  ASSERT_FALSE(j.is_null());
  expect_dataset(j, kFirstLengths);
}

TEST(ZarrWriter, RefusesInvalidUse) {
  test::TempDir dir("zarr-errors");
  const fs::path root = dir / "replay.zarr";
  write_dataset(root, ZarrStoreKind::Directory);
  const auto open = [](const fs::path& path, ZarrStoreKind kind, ZarrOpenMode mode) {
    ZarrReplayBufferWriter w(path, kind, {mode});
  };
  EXPECT_THROW(open(root, ZarrStoreKind::Directory, ZarrOpenMode::Create), ConfigError);
  EXPECT_THROW(open(dir / "x.zarr.zip", ZarrStoreKind::Zip, ZarrOpenMode::Append), ConfigError);
  // A folder that is no ReplayBuffer.
  EXPECT_THROW(open(dir.path(), ZarrStoreKind::Directory, ZarrOpenMode::Append), FormatError);

  ZarrReplayBufferWriter writer(dir / "new.zarr", ZarrStoreKind::Directory);
  for (const auto& spec : specs()) writer.define_array(spec);
  EXPECT_THROW(writer.define_array(specs()[0]), ConfigError);  // twice
  EXPECT_THROW(writer.define_array({"bad/key", ZarrDtype::UInt8, {1}, 1, {}}), ConfigError);
  EXPECT_THROW(writer.define_array({"zero", ZarrDtype::UInt8, {1}, 0, {}}), ConfigError);
  const std::vector<double> doubles(kActionDims, 0.0);
  EXPECT_THROW(writer.append_rows("action", std::span<const double>(doubles)), ConfigError);
  const std::vector<float> partial_row(kActionDims - 1, 0.0f);
  EXPECT_THROW(writer.append_rows("action", std::span<const float>(partial_row)), ConfigError);
  EXPECT_THROW(writer.append_rows("nope", std::span<const float>(partial_row)), ConfigError);
  const std::vector<float> action(kActionDims, 0.0f);
  writer.append_rows("action", std::span<const float>(action));
  try {
    writer.end_episode();
    ADD_FAILURE() << "uneven rows accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("data/"), std::string::npos) << e.what();
  }
}

TEST(ZarrWriter, WithoutCloseNothingHalfWrittenRemains) {
  test::TempDir dir("zarr-abandon");
  {
    ZarrReplayBufferWriter zip(dir / "a.zarr.zip", ZarrStoreKind::Zip);
    ZarrReplayBufferWriter folder(dir / "a.zarr", ZarrStoreKind::Directory);
    for (const auto& spec : specs()) {
      zip.define_array(spec);
      folder.define_array(spec);
    }
    append_episode(zip, 0, 12);
    append_episode(folder, 0, 12);
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ZarrWriter, UnfinishedEpisodeIsDroppedAtClose) {
  test::TempDir dir("zarr-unfinished");
  const fs::path root = dir / "replay.zarr.zip";
  {
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Zip);
    for (const auto& spec : specs()) writer.define_array(spec);
    std::uint64_t step = 0;
    for (const auto length : kFirstLengths) {
      append_episode(writer, step, length);
      step += length;
    }
    // 11 more image rows fill (and write) chunks past the last episode end.
    const std::vector<std::uint8_t> frame(kImageBytes, 0xAB);
    for (int i = 0; i < 11; ++i)
      writer.append_rows("camera0_rgb", std::span<const std::uint8_t>(frame));
    writer.close();
  }
  const json j = read_back(root, "summary");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j.at("data").at("camera0_rgb").at("shape")[0], 24);
  EXPECT_EQ(j.at("zip_crc_ok"), true);
}

// Over 65535 entries the zip needs its zip64 end records.
TEST(ZarrWriter, ZipWithMoreThan65535EntriesUsesZip64) {
  test::TempDir dir("zarr-zip64");
  const fs::path root = dir / "many.zarr.zip";
  constexpr std::uint64_t kSteps = 66'000;
  std::int64_t expected_sum = 0;
  {
    ZarrReplayBufferWriter writer(root, ZarrStoreKind::Zip);
    writer.define_array({"tick", ZarrDtype::UInt8, {}, 1, ZarrCompressor::none()});
    std::vector<std::uint8_t> values(kSteps);
    for (std::uint64_t s = 0; s < kSteps; ++s) {
      values[s] = static_cast<std::uint8_t>(s % 251);
      expected_sum += values[s];
    }
    writer.append_rows("tick", std::span<const std::uint8_t>(values));
    writer.end_episode();
    writer.close();
  }
  const json j = read_back(root, "summary");
  ASSERT_FALSE(j.is_null());
  EXPECT_GT(j.at("zip_entries").get<std::uint64_t>(), 65535U);
  EXPECT_EQ(j.at("zip_crc_ok"), true);
  EXPECT_EQ(j.at("data").at("tick").at("shape")[0], kSteps);
  EXPECT_EQ(j.at("data").at("tick").at("sum"), expected_sum);
}

}  // namespace
}  // namespace seedumi
