// A mapping trained with the history memory: its layout names the memory's segments, survives
// save/load, and a layout this build does not know is refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"

using namespace seedumi;
using namespace seedumi::learn;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kJoints = 20;
constexpr std::size_t kK = 1;

std::vector<std::string> joint_names() {
  std::vector<std::string> n;
  for (std::size_t j = 0; j < kJoints; ++j) n.push_back("j" + std::to_string(j));
  return n;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test-tmp" / ("learn_memory_" + name);
  fs::remove_all(dir);
  return dir;
}

// A small net on the memory layout's width: y = the current encoders plus the onset travel.
MlpRegressor memory_model(Matrix& x) {
  const std::size_t width = HistoryFeatures::feature_count(kK, HistoryMemory::ContactOnset);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  x = Matrix(300, width);
  Matrix y(300, kJoints);
  for (std::size_t r = 0; r < x.rows; ++r) {
    for (std::size_t c = 0; c < width; ++c) x.at(r, c) = u(rng);
    for (std::size_t j = 0; j < kJoints; ++j)
      y.at(r, j) = x.at(r, j) + 0.5f * x.at(r, (kK + 3) * kJoints + j);
  }
  MlpConfig c;
  c.hidden_sizes = {16};
  c.max_epochs = 3;
  c.batch_size = 64;
  c.seed = 3;
  return MlpRegressor::train(x, y, c);
}

ArtifactMetadata memory_metadata() {
  ArtifactMetadata m;
  m.joint_order = joint_names();
  m.history_length_k = kK;
  m.input_layout = standard_input_layout(kJoints, kK, HistoryMemory::ContactOnset);
  return m;
}

}  // namespace

TEST(MappingModelMemory, TheLayoutNamesTheMemorysSegmentsInTheBuildersOrder) {
  const auto off = standard_input_layout(kJoints, 4);
  EXPECT_EQ(standard_input_layout(kJoints, 4, HistoryMemory::Off).size(), off.size());
  const auto on = standard_input_layout(kJoints, 4, HistoryMemory::ContactOnset);
  ASSERT_EQ(on.size(), off.size() + 3);
  std::size_t width = 0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    if (i < off.size()) {
      EXPECT_EQ(on[i].name, off[i].name);
    }
    width += on[i].width;
  }
  EXPECT_EQ(on[4].name, "onset_travel");
  EXPECT_EQ(on[5].name, "onset_time_s");
  EXPECT_EQ(on[6].name, "long_difference");
  EXPECT_EQ(width, HistoryFeatures::feature_count(4, HistoryMemory::ContactOnset));
  EXPECT_EQ(history_memory_of_layout(off, kJoints, 4, "m"), HistoryMemory::Off);
  EXPECT_EQ(history_memory_of_layout(on, kJoints, 4, "m"), HistoryMemory::ContactOnset);
  // Another K is another layout: no memory of this build matches it.
  EXPECT_THROW((void)history_memory_of_layout(on, kJoints, 3, "m"), ConfigError);
}

TEST(MappingModelMemory, AMemoryModelRoundTripsThroughSaveAndLoad) {
  Matrix x;
  const MlpRegressor model = memory_model(x);
  const fs::path dir = fresh_dir("roundtrip");
  save_artifact(model, memory_metadata(), dir);
  MappingModel loaded = MappingModel::load(dir, {joint_names(), kK});
  EXPECT_EQ(loaded.input_size(), x.cols);
  EXPECT_EQ(history_memory_of_layout(loaded.metadata().input_layout, kJoints, kK, "m"),
            HistoryMemory::ContactOnset);
  const Matrix want = model.predict(x);
  const Matrix got = loaded.predict(x);
  ASSERT_EQ(got.data.size(), want.data.size());
  for (std::size_t i = 0; i < got.data.size(); ++i) EXPECT_NEAR(got.data[i], want.data[i], 1e-5);
}

TEST(MappingModelMemory, ALayoutThisBuildDoesNotKnowIsRefusedByName) {
  Matrix x;
  const MlpRegressor model = memory_model(x);
  const fs::path dir = fresh_dir("unknown");
  save_artifact(model, memory_metadata(), dir);
  // A newer build's segment name (same widths): the model loads, its features are unknown.
  nlohmann::json j;
  {
    std::ifstream in(dir / kMetadataFileName);
    j = nlohmann::json::parse(in);
  }
  j["input_layout"][5]["name"] = "onset_peak_speed";
  {
    std::ofstream out(dir / kMetadataFileName);
    out << j.dump(2);
  }
  const MappingModel loaded = MappingModel::load(dir, {joint_names(), kK});
  try {
    (void)history_memory_of_layout(loaded.metadata().input_layout, kJoints, kK,
                                   (dir / kMetadataFileName).string());
    FAIL() << "an unknown layout was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("onset_peak_speed"), std::string::npos) << what;
    EXPECT_NE(what.find("metadata.json"), std::string::npos) << what;
    EXPECT_NE(what.find("contact-onset"), std::string::npos) << what;
  }
}
