// One history builder: a mapping trained with the history memory is replayed (and so run by
// teleop and the export, which stream through ReplayMapping) on the features it was trained on,
// as its stored input layout names them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app/pipelines/calibration/paired_dataset.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"
#include "paired_replay_test_data.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;

namespace {

// The synthetic motion at 1 kHz, on the paired dataset's clock.
TimedJointStream synthetic_stream(std::size_t rows) {
  TimedJointStream s;
  for (std::size_t i = 0; i < rows; ++i) {
    s.t_rel_ns.push_back(static_cast<TimeNs>(i) * kNsPerMs);
    s.value_rad.push_back(test::synthetic_encoders(static_cast<double>(i) * 1e-3));
  }
  return s;
}

learn::Matrix concat(const learn::Matrix& a, const learn::Matrix& b) {
  learn::Matrix out(a.rows, a.cols + b.cols);
  for (std::size_t r = 0; r < a.rows; ++r) {
    for (std::size_t c = 0; c < a.cols; ++c) out.at(r, c) = a.at(r, c);
    for (std::size_t c = 0; c < b.cols; ++c) out.at(r, a.cols + c) = b.at(r, c);
  }
  return out;
}

}  // namespace

TEST(ReplayHistoryMemory, ReplayFeedsTheModelTheFeaturesTrainingBuilt) {
  test::TempDir dir{"replay-memory"};
  const auto folder = dir.path() / "memory-mapping";
  constexpr std::size_t k = 4;
  test::write_tiny_artifact(folder, k, HistoryMemory::ContactOnset);
  ReplayMapping mapping = ReplayMapping::load({ReplayMappingKind::Learned, folder}, k);
  EXPECT_EQ(mapping.history_memory(), HistoryMemory::ContactOnset);

  // Training's rows: pair_streams with the memory, e ⊕ h (as the calibration builds f's input).
  const TimedJointStream s = synthetic_stream(1500);
  PairingOptions po;
  po.history_length_k = k;
  po.history_memory = HistoryMemory::ContactOnset;
  const PairedDataset d = pair_streams(s, s, s, po);
  ASSERT_EQ(d.rows(), s.t_rel_ns.size());
  ASSERT_EQ(d.h_h.cols, kJointCount * (k + 5));
  const learn::MappingModel model = learn::MappingModel::load(folder, {wuji_joint_names(), k});
  const learn::Matrix want = model.predict(concat(d.e_h, d.h_h));

  mapping.reset();
  for (std::size_t i = 0; i < s.t_rel_ns.size(); ++i) {
    const auto q = mapping.command({static_cast<double>(s.t_rel_ns[i]) * 1e-9, s.value_rad[i]});
    ASSERT_TRUE(q.has_value()) << i;
    for (std::size_t j = 0; j < kJointCount; ++j)
      ASSERT_NEAR((*q)[j], want.at(i, j), 1e-4) << "row " << i << " joint " << j;
  }
}

TEST(ReplayHistoryMemory, AnM1MappingStaysOnM1Features) {
  test::TempDir dir{"replay-memory-off"};
  const auto folder = dir.path() / "m1-mapping";
  test::write_tiny_artifact(folder, 4);
  const ReplayMapping mapping = ReplayMapping::load({ReplayMappingKind::Learned, folder}, 4);
  EXPECT_EQ(mapping.history_memory(), HistoryMemory::Off);
}

TEST(ReplayHistoryMemory, ALayoutThisBuildDoesNotKnowIsRefusedByName) {
  test::TempDir dir{"replay-memory-unknown"};
  const auto folder = dir.path() / "future-mapping";
  test::write_tiny_artifact(folder, 4, HistoryMemory::ContactOnset);
  const auto meta = folder / learn::kMetadataFileName;
  nlohmann::json j;
  {
    std::ifstream in(meta);
    j = nlohmann::json::parse(in);
  }
  j["input_layout"][6]["name"] = "long_difference_500ms";
  {
    std::ofstream out(meta);
    out << j.dump(2);
  }
  try {
    (void)ReplayMapping::load({ReplayMappingKind::Learned, folder}, 4);
    FAIL() << "a mapping with an unknown feature set was loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("long_difference_500ms"), std::string::npos) << e.what();
  }
}
