// End to end at a tiny scale over a catalog: structure of the report and the episodes it
// recorded, not learning quality.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>

#include "app/pipelines/calibration/catalog_calibration.hpp"
#include "core/errors.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi {
namespace {

std::size_t count(const Catalog& catalog, EpisodeKind kind,
                  std::optional<EpisodeStatus> status = EpisodeStatus::Complete) {
  EpisodeFilter f;
  f.kind = kind;
  f.status = status;
  return catalog.count_episodes(f);
}

// No row is left half-committed, whatever a stage did.
void expect_no_recording_rows(const Catalog& catalog) {
  EpisodeFilter f;
  f.status = EpisodeStatus::Recording;
  EXPECT_EQ(catalog.count_episodes(f), 0U);
}

TEST(CalibrationPipeline, TinyRunEndToEndGivesFiniteMetricsForAllThreeMappings) {
  test::TempDir dir("seedumi-calibration");
  Catalog catalog(dir / "catalog.sqlite");
  const CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  std::set<std::string> stages;
  const CalibrationReport report = run_calibration_over_catalog(
      DataRoot(dir.path()), catalog, "sim", options,
      [&](const CalibrationProgress& p) { stages.insert(stage_name(p.stage)); });
  ASSERT_FALSE(report.cancelled);
  // Every episode the run stands on is in the catalog: one babbling run, the demos, the
  // training replays and the validation and test replays of the six mappings (P-, P+, the
  // polynomial and the three baselines).
  EXPECT_EQ(count(catalog, EpisodeKind::Babbling), 1U);
  EXPECT_EQ(count(catalog, EpisodeKind::HumanDemo), 15U);
  EXPECT_EQ(count(catalog, EpisodeKind::RobotReplay), 5U + 2U * 6U * 5U);
  expect_no_recording_rows(catalog);
  EXPECT_EQ(report.babbling_uids.size(), 1U);
  EXPECT_EQ(report.train_episode_uids.size(), 5U);
  EXPECT_EQ(report.heldout_episode_uids.size(), 5U);
  EXPECT_EQ(report.test_episode_uids.size(), 5U);
  EXPECT_EQ(report.replay_uids.size(), 5U);
  for (const std::string& uid : report.replay_uids) {
    const auto link = catalog.source_of(uid);
    ASSERT_TRUE(link) << uid;
    EXPECT_NE(std::find(report.train_episode_uids.begin(), report.train_episode_uids.end(),
                        link->human_uid),
              report.train_episode_uids.end());
  }
  EXPECT_GT(report.babbling_samples, 0U);
  EXPECT_GT(report.paired_rows, 0U);
  for (const char* s : {"babbling", "recording", "fit_f0", "demonstrate", "paired_replay", "fit_g",
                        "finetune", "evaluate"})
    EXPECT_TRUE(stages.count(s)) << s;

  // Validation and test grasps are other seeds than the training ones and than each other.
  EXPECT_EQ(report.train_seeds.size(), 5 * options.train_grasps_per_object);
  EXPECT_EQ(report.heldout_seeds.size(), 5 * options.heldout_grasps_per_object);
  EXPECT_EQ(report.test_seeds.size(), 5 * options.test_grasps_per_object);
  for (const auto seed : report.heldout_seeds) {
    EXPECT_EQ(std::count(report.train_seeds.begin(), report.train_seeds.end(), seed), 0);
    EXPECT_EQ(std::count(report.test_seeds.begin(), report.test_seeds.end(), seed), 0);
  }
  for (const auto seed : report.test_seeds)
    EXPECT_EQ(std::count(report.train_seeds.begin(), report.train_seeds.end(), seed), 0);
  // Every split scored every mapping, and the run wore the units its seed gives.
  EXPECT_EQ(report.test_mappings.size(), report.mappings.size());
  EXPECT_EQ(report.exo_units.human, exo_unit_seeds(options).human);
  EXPECT_EQ(report.exo_units.robot, exo_unit_seeds(options).robot);

  ASSERT_EQ(report.objects.size(), 5U);
  // P-, P+, the polynomial, then the baselines, every one scored on the same rows (the split
  // comes from the human side, not from the mapping being scored).
  ASSERT_EQ(report.mappings.size(), 6U);
  EXPECT_EQ(report.mappings[0].name, "p_minus");
  EXPECT_EQ(report.mappings[1].name, "p_plus");
  EXPECT_EQ(report.mappings[2].name, "polynomial");
  EXPECT_EQ(report.mappings[3].name, "robot_unit_inverse");
  EXPECT_EQ(report.mappings[4].name, "p_minus_offset");
  EXPECT_EQ(report.mappings[5].name, "polynomial_paired");
  for (const auto& m : report.mappings) {
    EXPECT_EQ(m.overall.contact.overall_samples, report.mappings[0].overall.contact.overall_samples)
        << m.name;
    EXPECT_EQ(m.overall.hold.overall_samples, report.mappings[0].overall.hold.overall_samples)
        << m.name;
    EXPECT_GT(m.overall.hold.overall_samples, 0U) << m.name;
    EXPECT_GT(m.overall.moving.overall_samples, 0U) << m.name;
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
  test::TempDir dir("seedumi-calibration");
  Catalog catalog(dir / "catalog.sqlite");
  CancelSource cancel;
  cancel.cancel();
  const CalibrationReport report =
      run_calibration_over_catalog(DataRoot(dir.path()), catalog, "sim",
                                   calibration_options(CalibrationScale::Tiny), {}, cancel.token());
  EXPECT_TRUE(report.cancelled);
  EXPECT_TRUE(report.mappings.empty());
  EXPECT_EQ(catalog.count_episodes(), 0U);
}

TEST(CalibrationPipeline, SplitThatOutgrowsItsSeedsIsRejected) {
  test::TempDir dir("seedumi-calibration");
  Catalog catalog(dir / "catalog.sqlite");
  CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  options.heldout_grasps_per_object = kSplitSeedSpan;  // 5 x the span: would overlap the test
  EXPECT_THROW(run_calibration_over_catalog(DataRoot(dir.path()), catalog, "sim", options),
               ConfigError);
  EXPECT_EQ(catalog.count_episodes(), 0U);
}

}  // namespace
}  // namespace seedumi

namespace seedumi {
namespace {

TEST(CatalogCalibration, StagesOutOfOrderSayWhatComesFirst) {
  test::TempDir dir("seedumi-calibration");
  Catalog catalog(dir / "catalog.sqlite");
  CatalogCalibration session(DataRoot(dir.path()), catalog, "sim",
                             calibration_options(CalibrationScale::Tiny));
  try {
    session.fit_initial();
    FAIL() << "fit without babbling";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("babbling"), std::string::npos) << e.what();
  }
  EXPECT_THROW(session.refine_round(), ConfigError);
  EXPECT_THROW(session.evaluate(), ConfigError);
}

TEST(CatalogCalibration, TwoRoundsReportEachRoundAndACancelledRoundChangesNothing) {
  test::TempDir dir("seedumi-calibration");
  Catalog catalog(dir / "catalog.sqlite");
  CalibrationOptions options = calibration_options(CalibrationScale::Tiny);
  options.unseen_objects = {"sponge_block"};
  CatalogCalibration session(DataRoot(dir.path()), catalog, "sim", options);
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

  const std::size_t replays_after_round1 = count(catalog, EpisodeKind::RobotReplay);

  // Cancelled after round 2 scored round 1's P+ on the held-out demos and replayed two training
  // demos: those episodes stay (complete, linked), the round commits nothing.
  CancelSource cancel;
  std::size_t events = 0;
  EXPECT_EQ(session.refine_round(
                [&](const CalibrationProgress& p) {
                  if (p.stage == CalibrationStage::PairedReplay && ++events == 2) cancel.cancel();
                },
                cancel.token()),
            StageResult::Cancelled);
  EXPECT_EQ(session.rounds_done(), 1U);
  EXPECT_EQ(session.report().f_plus_model->layers().front().weight, f_after_round1);
  EXPECT_EQ(session.report().replay_uids.size(), 4U);
  expect_no_recording_rows(catalog);
  EXPECT_GT(count(catalog, EpisodeKind::RobotReplay), replays_after_round1);

  ASSERT_EQ(session.refine_round(), StageResult::Done);
  ASSERT_EQ(session.evaluate(), StageResult::Done);
  const CalibrationReport& r = session.report();
  ASSERT_EQ(r.rounds.size(), 2U);
  ASSERT_TRUE(r.rounds[0].p_plus.has_value());
  ASSERT_TRUE(r.rounds[1].p_plus.has_value());
  EXPECT_FALSE(r.rounds[0].finetune_loss.empty());
  EXPECT_FALSE(r.rounds[1].g_loss.empty());
  ASSERT_EQ(r.mappings.size(), 6U);
  EXPECT_TRUE(r.mappings[1].per_object.count("sponge_block"));
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["rounds"].size(), 2U);
  EXPECT_EQ(j["unseen_objects"][0], "sponge_block");
}

}  // namespace
}  // namespace seedumi
