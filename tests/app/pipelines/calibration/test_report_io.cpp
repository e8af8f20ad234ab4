// A calibration report read back from its JSON gives the figures it was written with, and the
// committed quick-scale report (docs/results/quick-human-split) reads back with the numbers
// docs/RESULTS.md quotes from it.
#include <gtest/gtest.h>

#include <fstream>

#include "core/calibration/calibration_report_io.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

TrackingMetrics metrics(double free_rad, double contact_rad, std::size_t samples) {
  TrackingMetrics m;
  m.free_space.overall_rmse_rad = free_rad;
  m.free_space.overall_samples = samples;
  m.contact.overall_rmse_rad = contact_rad;
  m.contact.overall_samples = samples / 2;
  m.all.overall_rmse_rad = 0.5 * (free_rad + contact_rad);
  m.all.overall_samples = samples + samples / 2;
  m.hold.overall_rmse_rad = 0.8 * contact_rad;
  m.hold.overall_samples = samples / 4;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    m.free_space.rmse_rad[j] = free_rad + 0.001 * double(j);
    m.contact.rmse_rad[j] = contact_rad + 0.002 * double(j);
  }
  m.contact_excess.overall_rad = contact_excess_rad(contact_rad, free_rad);
  return m;
}

CalibrationReport sample_report() {
  CalibrationReport r;
  r.train_seeds = {1, 2, 3};
  r.heldout_seeds = {100001, 100002};
  r.objects = {"rigid_block", "rubber_ball"};
  r.paired_rows = 1234;
  r.options.unseen_objects = {"rubber_ball"};
  r.options.refine_rounds = 2;
  for (const auto& [name, free, contact] :
       {std::tuple{"p_minus", 0.020, 0.030}, std::tuple{"p_plus", 0.010, 0.015},
        std::tuple{"polynomial", 0.025, 0.028}}) {
    MappingEvaluation e;
    e.name = name;
    e.overall = metrics(free, contact, 4000);
    e.per_object["rigid_block"] = metrics(free * 1.1, contact * 1.2, 2000);
    e.per_object["rubber_ball"] = metrics(free * 0.9, contact * 0.8, 2000);
    r.mappings.push_back(e);
  }
  r.rounds.resize(2);
  r.rounds[0].round = 1;
  r.rounds[0].finetune_loss = {0.5, 0.4};
  r.rounds[1].round = 2;
  return r;
}

TEST(CalibrationReportIo, ReadsBackWhatToJsonWrote) {
  const CalibrationReport written = sample_report();
  const CalibrationReport read = report_from_json(to_json(written), "test");
  ASSERT_EQ(read.mappings.size(), written.mappings.size());
  for (std::size_t i = 0; i < written.mappings.size(); ++i) {
    const MappingEvaluation& a = written.mappings[i];
    const MappingEvaluation& b = read.mappings[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_DOUBLE_EQ(a.overall.contact.overall_rmse_rad, b.overall.contact.overall_rmse_rad);
    EXPECT_DOUBLE_EQ(a.overall.free_space.overall_rmse_rad, b.overall.free_space.overall_rmse_rad);
    EXPECT_DOUBLE_EQ(a.overall.hold.overall_rmse_rad, b.overall.hold.overall_rmse_rad);
    EXPECT_EQ(a.overall.contact.overall_samples, b.overall.contact.overall_samples);
    EXPECT_DOUBLE_EQ(a.overall.contact.rmse_rad[7], b.overall.contact.rmse_rad[7]);
    EXPECT_DOUBLE_EQ(a.overall.contact_excess.overall_rad, b.overall.contact_excess.overall_rad);
    ASSERT_EQ(b.per_object.size(), 2u);
    EXPECT_DOUBLE_EQ(a.per_object.at("rubber_ball").contact.overall_rmse_rad,
                     b.per_object.at("rubber_ball").contact.overall_rmse_rad);
  }
  EXPECT_EQ(read.train_seeds, written.train_seeds);
  EXPECT_EQ(read.heldout_seeds, written.heldout_seeds);
  EXPECT_EQ(read.objects, written.objects);
  EXPECT_EQ(read.options.unseen_objects, written.options.unseen_objects);
  EXPECT_EQ(read.paired_rows, written.paired_rows);
  ASSERT_EQ(read.rounds.size(), 2u);
  EXPECT_EQ(read.rounds[0].finetune_loss, written.rounds[0].finetune_loss);
  // The verdict on the read-back report is the verdict on the written one.
  EXPECT_EQ(judge_report(read).validation, judge_report(written).validation);
  // And writing it again gives the same figures.
  EXPECT_EQ(to_json(read)["mappings"], to_json(written)["mappings"]);
}

TEST(CalibrationReportIo, MissingOrWrongFieldsAreNamed) {
  nlohmann::json j = to_json(sample_report());
  j["mappings"]["p_plus"].erase("contact_samples");
  try {
    (void)report_from_json(j, "mappings/map-x/report.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("map-x/report.json"), std::string::npos) << what;
    EXPECT_NE(what.find("mappings.p_plus.contact_samples"), std::string::npos) << what;
  }
  j = to_json(sample_report());
  j["mappings"]["p_minus"]["joint_free_rmse_rad"] = {1.0, 2.0};
  EXPECT_THROW((void)report_from_json(j, "x"), ConfigError);
  EXPECT_THROW((void)report_from_json(nlohmann::json::array(), "x"), ConfigError);
  EXPECT_THROW((void)report_from_json(nlohmann::json::object(), "x"), ConfigError);
}

TEST(CalibrationReportIo, ReadsTheCommittedQuickScaleReport) {
  std::ifstream in(std::string(SEEDUMI_SOURCE_DIR) + "/docs/results/quick-human-split/report.json");
  ASSERT_TRUE(in.good());
  const CalibrationReport r = report_from_json(nlohmann::json::parse(in), "report.json");
  const MappingEvaluation* minus = find_evaluation(r, "p_minus");
  const MappingEvaluation* plus = find_evaluation(r, "p_plus");
  ASSERT_NE(minus, nullptr);
  ASSERT_NE(plus, nullptr);
  // docs/RESULTS.md, seed 1: P+/P- under contact 0.53, five calibration objects, and the verdict
  // the report recorded.
  const double ratio =
      plus->overall.contact.overall_rmse_rad / minus->overall.contact.overall_rmse_rad;
  EXPECT_NEAR(ratio, 0.53, 0.005);
  EXPECT_EQ(plus->per_object.size(), 5u);
  EXPECT_TRUE(judge_report(r).passed());
}

}  // namespace
}  // namespace seedumi
