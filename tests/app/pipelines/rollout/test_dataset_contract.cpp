// The rollout reads the observation contract from the dataset's manifest.json
// (the fields `seedumi export` writes under "options"), and names what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "app/pipelines/rollout/dataset_contract.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "dataset_contract";

void write_manifest(const std::string& text) {
  std::filesystem::create_directories(kDir);
  std::ofstream(kDir / "manifest.json") << text;
}

// As dataset_export.cpp's options_json writes it (a P+ LeRobot export, pinhole images).
const char* kManifest = R"({
  "format": "lerobot", "condition": "P+",
  "options": {"format": "lerobot", "condition": "P+", "mapping_uid": "map-7", "fps": 15.0,
              "image_size": [160, 120], "wrist_rotation": "rot6d",
              "wrist_frame": "absolute", "wrist_in_observation": true,
              "action_timing": "next_tick", "skip_incomplete": true, "act_equal_length": "keep",
              "valid_fraction": 0.2, "seed": 1,
              "image_projection": {"kind": "pinhole", "fov_deg": 100.0,
                "lens": {"model": "kannala_brandt_kb4", "width": 800, "height": 800,
                         "fx": 285.0, "fy": 285.0, "cx": 399.5, "cy": 399.5,
                         "k": [0.02, -0.01, 0.003, -0.0005], "fov_deg": 150.0}}}})";

TEST(DatasetContract, ReadsTheExportOptions) {
  write_manifest(kManifest);
  const DatasetContract c = read_dataset_contract(kDir);
  EXPECT_EQ(c.condition, "P+");
  EXPECT_EQ(c.mapping_uid, "map-7");
  EXPECT_EQ(c.sample.fps, 15.0);
  EXPECT_EQ(c.sample.image_width, 160);
  EXPECT_EQ(c.sample.image_height, 120);
  EXPECT_EQ(c.sample.wrist_rotation, WristRotation::Rot6d);
  EXPECT_EQ(c.sample.wrist_frame, WristFrame::Absolute);
  EXPECT_EQ(c.sample.wrist_in_observation, WristInObservation::Included);
  EXPECT_EQ(c.sample.action_timing, ActionTiming::NextTick);
  EXPECT_EQ(c.sample.projection, ImageProjection::Pinhole);
  EXPECT_EQ(c.sample.lens.width, 800);
  EXPECT_DOUBLE_EQ(c.sample.lens.k[2], 0.003);
  EXPECT_EQ(action_width(c.sample), 29u);
}

TEST(DatasetContract, NamesWhatIsWrong) {
  std::filesystem::remove_all(kDir);
  std::filesystem::create_directories(kDir);
  const auto message = [] {
    try {
      read_dataset_contract(kDir);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message().find("no manifest.json"), std::string::npos) << message();
  std::string m = kManifest;
  write_manifest(m.replace(m.find("\"rot6d\""), 7, "\"euler\""));
  EXPECT_NE(message().find("wrist_rotation"), std::string::npos) << message();
  m = kManifest;
  write_manifest(m.replace(m.find("[160, 120]"), 10, "\"big\""));
  EXPECT_NE(message().find("manifest.json"), std::string::npos) << message();
  write_manifest(R"({"format": "lerobot", "condition": "T"})");
  EXPECT_NE(message().find("\"options\""), std::string::npos) << message();
}

}  // namespace
}  // namespace seedumi
