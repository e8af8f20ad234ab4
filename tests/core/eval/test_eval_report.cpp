// A campaign in the catalog (schema version 5): cells registered once,
// rollouts filed per cell, the state read back with the episodes' labels,
// interrupted rollouts not counted, and the Table-1 report built from it.
#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/eval/campaign_state.hpp"
#include "core/eval/eval_report.hpp"
#include "tests/core/eval/eval_test_support.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
using namespace seedumi::eval_test;

namespace {

struct Fixture {
  test::TempDir dir;
  Catalog catalog{dir.path() / "catalog.sqlite"};
  Campaign campaign = parse_campaign(campaign_json(), "c.json", "/base");
  int next = 0;
  Fixture() { register_campaign(catalog, campaign); }
  // Files a rollout for the cell; returns its uid.
  std::string file(const std::string& task, ExportCondition condition, std::optional<bool> label,
                   const std::string& end = "completed",
                   EpisodeStatus status = EpisodeStatus::Complete) {
    const std::string uid = add_rollout(catalog, ++next, task, status);
    catalog.add_campaign_rollout({campaign.name, task, "act", condition, uid, end, 0});
    if (label) catalog.set_success(uid, label);
    return uid;
  }
};

}  // namespace

TEST(EvalCatalog, RegistersOnceAndRefusesADifferentDefinition) {
  Fixture f;
  EXPECT_EQ(f.catalog.schema_version(), 5);
  register_campaign(f.catalog, f.campaign);  // the same again: a resumed run
  ASSERT_EQ(f.catalog.campaigns().size(), 1u);
  EXPECT_EQ(f.catalog.campaign_cells("c1").size(), 4u);
  Campaign other = f.campaign;
  other.rollouts_per_cell = 5;
  EXPECT_THROW(register_campaign(f.catalog, other), ConfigError);
  EXPECT_THROW(f.catalog.campaign_rollouts("nope"), ConfigError);
  try {
    load_campaign(f.catalog, "nope");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("it has: c1"), std::string::npos) << e.what();
  }
}

TEST(EvalCatalog, FilingChecksTheCellAndTheEpisode) {
  Fixture f;
  const std::string uid = f.file("ball_throwing", ExportCondition::T, true);
  EXPECT_THROW(f.catalog.add_campaign_rollout(
                   {"c1", "ball_throwing", "act", ExportCondition::T, uid, "", 0}),
               ConfigError);  // already filed
  const std::string other = add_rollout(f.catalog, 99, "ball_throwing");
  EXPECT_THROW(f.catalog.add_campaign_rollout(
                   {"c1", "ball_throwing", "act", ExportCondition::PMinus, other, "completed", 0}),
               ConfigError);  // no such cell
  EXPECT_THROW(f.catalog.add_campaign_rollout(
                   {"c1", "ball_throwing", "act", ExportCondition::T, "ep-none", "completed", 0}),
               ConfigError);  // no such episode
}

TEST(EvalCatalog, StateCountsCompleteRunsAndReadsTheLabels) {
  Fixture f;
  f.file("ball_throwing", ExportCondition::T, true);
  f.file("ball_throwing", ExportCondition::T, std::nullopt, "cancelled");  // redone
  f.file("ball_throwing", ExportCondition::T, false);
  f.file("ball_throwing", ExportCondition::T, std::nullopt, "completed",
         EpisodeStatus::Recording);  // killed mid-rollout: redone
  const std::string late = f.file("ball_throwing", ExportCondition::T, std::nullopt);
  f.file("ball_throwing", ExportCondition::T, true);  // beyond the 3 planned: not counted
  const CampaignState s = load_campaign_state(f.catalog, "c1");
  const CellState& t = s.cells[0];
  ASSERT_EQ(t.cell.condition, ExportCondition::T);
  EXPECT_EQ(t.rollouts.size(), 6u);
  EXPECT_EQ(t.counted(), 3);
  EXPECT_EQ(t.successes(), 1);
  EXPECT_EQ(t.failures(), 1);
  EXPECT_EQ(t.unlabelled(), 1);
  EXPECT_EQ(t.missing(), 0);
  EXPECT_EQ(s.cells[1].missing(), 3);
  EXPECT_EQ(s.planned(), 12);
  EXPECT_EQ(s.counted(), 3);
  // The label is the catalog's: an operator's override shows at once.
  f.catalog.set_success(late, true);
  EXPECT_EQ(load_campaign_state(f.catalog, "c1").cells[0].successes(), 2);
  // A discarded rollout no longer counts: the one filed after it takes its place.
  f.catalog.discard(late);
  const CellState after = load_campaign_state(f.catalog, "c1").cells[0];
  EXPECT_EQ(after.counted(), 3);
  EXPECT_EQ(after.successes(), 2);
  EXPECT_EQ(after.unlabelled(), 0);
  EXPECT_FALSE(after.rollouts[4].counts);
  EXPECT_TRUE(after.rollouts[5].counts);
}

TEST(EvalReport, BuildsTheMatrixMeansAndIntervals) {
  Fixture f;
  for (auto label : {true, true, false}) f.file("ball_throwing", ExportCondition::T, label);
  for (auto label : {true, true, true}) f.file("ball_throwing", ExportCondition::PPlus, label);
  f.file("air_freshener_spray", ExportCondition::T, false);
  f.file("air_freshener_spray", ExportCondition::T, std::nullopt);
  const EvalReport r = build_report(load_campaign_state(f.catalog, "c1"));
  EXPECT_EQ(r.planned, 12);
  EXPECT_EQ(r.done, 8);
  const CellResult& bt = r.cell("ball_throwing", "act", ExportCondition::T);
  EXPECT_EQ(bt.successes, 2);
  EXPECT_EQ(bt.labelled(), 3);
  ASSERT_TRUE(bt.rate);
  EXPECT_NEAR(*bt.rate, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(bt.interval.low, wilson_interval(2, 3).low, 1e-12);
  const CellResult& at = r.cell("air_freshener_spray", "act", ExportCondition::T);
  EXPECT_EQ(at.unlabelled, 1);
  EXPECT_EQ(at.labelled(), 1);
  EXPECT_EQ(*at.rate, 0.0);
  EXPECT_FALSE(r.cell("air_freshener_spray", "act", ExportCondition::PPlus).rate);
  // means over rated cells: T (2/3 + 0) / 2, P+ 1 (one rated cell)
  EXPECT_NEAR(*r.condition_mean(ExportCondition::T), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(*r.condition_mean(ExportCondition::PPlus), 1.0, 1e-12);
  EXPECT_FALSE(r.condition_mean(ExportCondition::PMinus));
  EXPECT_NEAR(*r.task_means[0].rate, (2.0 / 3.0 + 1.0) / 2.0, 1e-12);
  EXPECT_TRUE(r.lifts.empty());  // no P- in this campaign
  EXPECT_EQ(r.rollouts.size(), 8u);

  const std::string md = report_markdown(r);
  EXPECT_NE(md.find("2/3 0.667 [0.208, 0.939]"), std::string::npos) << md;
  EXPECT_NE(md.find("0/1 0.000 [0.000, 0.793], 1 unlabelled, 2/3 done"), std::string::npos) << md;
  const std::string csv = report_csv(r);
  EXPECT_NE(csv.find("ball_throwing,act,P+,3,3,3,0,0,1.0000,"), std::string::npos) << csv;
}

TEST(EvalReport, LiftIsPPlusMinusPMinus) {
  test::TempDir dir;
  Catalog catalog(dir.path() / "catalog.sqlite");
  const Campaign c = parse_campaign(R"({"name": "lift", "tasks": ["ball_throwing"],
    "backbones": ["dp"], "rollouts_per_cell": 2,
    "conditions": [{"condition": "P-", "mapping": "m0"}, {"condition": "P+", "mapping": "m1"}],
    "cells": [{"task": "ball_throwing", "backbone": "dp", "condition": "P-", "policy": "replay:a"},
              {"task": "ball_throwing", "backbone": "dp", "condition": "P+", "policy": "replay:b"}]})",
                                    "lift.json", "/");
  register_campaign(catalog, c);
  int i = 0;
  for (auto [cond, label] : {std::pair{ExportCondition::PMinus, false},
                             {ExportCondition::PMinus, true},
                             {ExportCondition::PPlus, true},
                             {ExportCondition::PPlus, true}}) {
    const std::string uid = add_rollout(catalog, ++i, "ball_throwing");
    catalog.add_campaign_rollout({"lift", "ball_throwing", "dp", cond, uid, "completed", 0});
    catalog.set_success(uid, label);
  }
  const EvalReport r = build_report(load_campaign_state(catalog, "lift"));
  ASSERT_EQ(r.lifts.size(), 1u);
  EXPECT_NEAR(*r.lifts[0].lift, 0.5, 1e-12);
  EXPECT_NE(report_markdown(r).find("| ball_throwing | dp | +0.500 |"), std::string::npos);
}
