// End to end at a tiny scale: structure of the report, not learning quality.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>

#include "app/pipelines/calibration/calibration_pipeline.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

TEST(CalibrationPipeline, TinyRunEndToEndGivesFiniteMetricsForAllThreeMappings) {
  const CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  std::set<std::string> stages;
  const CalibrationReport report = run_calibration(
      options, [&](const CalibrationProgress& p) { stages.insert(stage_name(p.stage)); });
  ASSERT_FALSE(report.cancelled);
  EXPECT_GT(report.babbling_samples, 0U);
  EXPECT_GT(report.paired_rows, 0U);
  for (const char* s :
       {"babbling", "fit_f0", "demonstrate", "paired_replay", "fit_g", "finetune", "evaluate"})
    EXPECT_TRUE(stages.count(s)) << s;

  // Held-out grasps are other seeds than the training ones.
  EXPECT_EQ(report.train_seeds.size(), 5 * options.train_grasps_per_object);
  EXPECT_EQ(report.heldout_seeds.size(), 5 * options.heldout_grasps_per_object);
  for (const auto seed : report.heldout_seeds)
    EXPECT_EQ(std::count(report.train_seeds.begin(), report.train_seeds.end(), seed), 0);

  ASSERT_EQ(report.objects.size(), 5U);
  ASSERT_EQ(report.mappings.size(), 3U);
  EXPECT_EQ(report.mappings[0].name, "p_minus");
  EXPECT_EQ(report.mappings[1].name, "p_plus");
  EXPECT_EQ(report.mappings[2].name, "polynomial");
  for (const auto& m : report.mappings) {
    EXPECT_GT(m.overall.free_space.overall_samples, 0U) << m.name;
    EXPECT_GT(m.overall.contact.overall_samples, 0U) << m.name;
    EXPECT_TRUE(std::isfinite(m.overall.free_space.overall_rmse_rad)) << m.name;
    EXPECT_TRUE(std::isfinite(m.overall.contact.overall_rmse_rad)) << m.name;
    EXPECT_TRUE(std::isfinite(m.overall.all.overall_max_abs_rad)) << m.name;
    ASSERT_EQ(m.per_object.size(), 5U) << m.name;
    for (const auto& object : report.objects) {
      ASSERT_TRUE(m.per_object.count(object)) << m.name << " " << object;
      EXPECT_GT(m.per_object.at(object).all.overall_samples, 0U);
    }
  }
  const nlohmann::json j = to_json(report);
  for (const char* name : {"p_minus", "p_plus", "polynomial"}) {
    ASSERT_TRUE(j["mappings"].contains(name)) << name;
    EXPECT_TRUE(j["mappings"][name].contains("free_rmse_rad"));
    EXPECT_TRUE(j["mappings"][name].contains("contact_rmse_rad"));
    EXPECT_EQ(j["mappings"][name]["per_object"].size(), 5U);
  }
}

TEST(CalibrationPipeline, SetCancelFlagStopsBeforeAnyMapping) {
  CancelSource cancel;
  cancel.cancel();
  const CalibrationReport report =
      run_calibration(calibration_options(CalibrationScale::Tiny), {}, cancel.token());
  EXPECT_TRUE(report.cancelled);
  EXPECT_TRUE(report.mappings.empty());
}

TEST(CalibrationPipeline, OverlappingHeldOutSeedsAreRejected) {
  CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  options.heldout_seed_offset = 1;
  EXPECT_THROW(run_calibration(options), ConfigError);
}

}  // namespace
}  // namespace seedumi

namespace seedumi {
namespace {

TEST(CalibrationSession, StagesOutOfOrderSayWhatComesFirst) {
  CalibrationSession session(calibration_options(CalibrationScale::Tiny));
  try {
    session.fit_initial();
    FAIL() << "fit without babbling";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("babbling"), std::string::npos) << e.what();
  }
  EXPECT_THROW(session.refine_round(), ConfigError);
  EXPECT_THROW(session.evaluate(), ConfigError);
}

TEST(CalibrationSession, TwoRoundsReportEachRoundAndACancelledRoundChangesNothing) {
  CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  options.unseen_objects = {"sponge_block"};
  CalibrationSession session(options);
  std::size_t babbling_samples_seen = 0;
  std::size_t fit_epochs_seen = 0;
  ASSERT_EQ(session.babble([&](const CalibrationProgress& p) {
    if (p.sample) ++babbling_samples_seen;
  }),
            StageResult::Done);
  EXPECT_GT(babbling_samples_seen, 100U);  // one per simulated second of babbling
  ASSERT_EQ(session.fit_initial([&](const CalibrationProgress& p) {
    if (p.stage == CalibrationStage::FitMapping && p.val_loss) ++fit_epochs_seen;
  }),
            StageResult::Done);
  EXPECT_EQ(fit_epochs_seen, session.report().f0_loss.size());
  ASSERT_EQ(session.demonstrate(), StageResult::Done);
  // The unseen object is evaluated but never trained on.
  EXPECT_EQ(session.report().train_seeds.size(), 4 * options.train_grasps_per_object);
  EXPECT_EQ(session.report().heldout_seeds.size(), 5 * options.heldout_grasps_per_object);
  ASSERT_EQ(session.refine_round(), StageResult::Done);
  const auto f_after_round1 = session.report().f_plus_model->layers().front().weight;

  CancelSource cancel;
  std::size_t events = 0;
  EXPECT_EQ(session.refine_round(
                [&](const CalibrationProgress&) {
                  if (++events == 3) cancel.cancel();
                },
                cancel.token()),
            StageResult::Cancelled);
  EXPECT_EQ(session.rounds_done(), 1U);
  EXPECT_EQ(session.report().f_plus_model->layers().front().weight, f_after_round1);

  ASSERT_EQ(session.refine_round(), StageResult::Done);
  ASSERT_EQ(session.evaluate(), StageResult::Done);
  const CalibrationReport& r = session.report();
  ASSERT_EQ(r.rounds.size(), 2U);
  ASSERT_TRUE(r.rounds[0].p_plus.has_value());
  ASSERT_TRUE(r.rounds[1].p_plus.has_value());
  EXPECT_FALSE(r.rounds[0].finetune_loss.empty());
  EXPECT_FALSE(r.rounds[1].g_loss.empty());
  ASSERT_EQ(r.mappings.size(), 3U);
  EXPECT_TRUE(r.mappings[1].per_object.count("sponge_block"));
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["rounds"].size(), 2U);
  EXPECT_EQ(j["unseen_objects"][0], "sponge_block");
}

}  // namespace
}  // namespace seedumi
