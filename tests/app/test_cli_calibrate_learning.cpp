// A learning-quality regression test of the mapping calibration (paper §4, Eq. 1) at tiny scale:
// `calibrate all` end to end through the real CLI, then P+ must beat P− under contact on the
// held-out grasps by a ratio margin, with contact split by the human side's ground truth so both
// are scored on the same rows. A change that breaks the fine-tuning (Eq. 1's terms, g_φ, the
// paired rows, the replay) loses the margin and fails here. Ratios of errors, never times.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

namespace {

// Tiny scale (1 training + 1 held-out grasp per object, 16-unit nets) with enough epochs for
// f_θ0 and g_φ to be models at all: at tiny's own 3 epochs P− tracks at ~0.5 rad and P+'s
// ratio says nothing about Eq. 1. Measured on this machine, seeds 1-3 (docs/RESULTS.md
// "Regression test"): P+/P− contact RMSE 0.80, 0.83, 0.70 (the test runs seed 1; one torch thread,
// so a seed gives the same figures every run).
constexpr const char* kRun =
    "calibrate all --rig sim --scale tiny --seed 1 --f-epochs 30 --g-epochs 30 "
    "--finetune-epochs 30 --json";
// The margin P+ must keep, with room over the measured worst seed.
constexpr double kMaxContactRatio = 0.92;

fs::path data_dir() {
  return fs::temp_directory_path() / ("seedumi-learning-" + std::to_string(::getpid()));
}

double figure(const nlohmann::json& m, const char* key) {
  return m.at(key).get<double>();
}

}  // namespace

TEST(CalibrateLearning, PPlusBeatsPMinusUnderContactOnHeldOutGrasps) {
  fs::remove_all(data_dir());
  const nlohmann::json r = json_of(run_cli(data_dir(), kRun));
  ASSERT_TRUE(r.contains("mappings")) << r.dump(2);
  // Contact comes from the human side for every held-out demo, not from the replaying robot.
  const std::string source = r["scoring"]["contact_source"].get<std::string>();
  EXPECT_NE(source.find("ground-truth contact"), std::string::npos) << source;
  EXPECT_NE(source.find("on 5 of 5 episodes"), std::string::npos) << source;

  const auto& minus = r["mappings"]["p_minus"];
  const auto& plus = r["mappings"]["p_plus"];
  // Every mapping on the same rows: the same contact and hold samples.
  for (const auto& [name, m] : r["mappings"].items()) {
    EXPECT_EQ(m["contact_samples"], minus["contact_samples"]) << name;
    EXPECT_EQ(m["hold_samples"], minus["hold_samples"]) << name;
  }
  EXPECT_GT(minus["contact_samples"].get<std::size_t>(), 0U);
  EXPECT_GT(minus["hold_samples"].get<std::size_t>(), 0U);

  const double contact_ratio = figure(plus, "contact_rmse_rad") / figure(minus, "contact_rmse_rad");
  RecordProperty("p_plus_over_p_minus_contact", std::to_string(contact_ratio));
  EXPECT_LT(contact_ratio, kMaxContactRatio)
      << "P+ " << figure(plus, "contact_rmse_rad") << " rad vs P- "
      << figure(minus, "contact_rmse_rad") << " rad under contact on the held-out grasps";
  // What contact adds over free space shrinks too: Eq. 1 corrects contact, not only f_θ0.
  EXPECT_LT(figure(plus, "contact_excess_rad"), figure(minus, "contact_excess_rad"));
  // The report carries the verdict that judged P+ (per object), whichever way it went.
  ASSERT_TRUE(r.contains("verdict"));
  EXPECT_TRUE(r["verdict"].contains("failed_objects"));
  fs::remove_all(data_dir());
}
