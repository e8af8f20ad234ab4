// Campaign definitions: a valid one normalised (cells ordered, paths made
// absolute) and read back the same; each kind of bad field named in its error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/eval/campaign.hpp"
#include "tests/core/eval/eval_test_support.hpp"

using namespace seedumi;
using nlohmann::json;

namespace {

Campaign parse(const json& j) {
  return parse_campaign(j.dump(), "campaign.json", "/base");
}

json valid() {
  return json::parse(eval_test::campaign_json());
}

// The ConfigError's message, or "" when it parsed.
std::string error_of(const json& j) {
  try {
    parse(j);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const json& j, const std::string& part) {
  const std::string e = error_of(j);
  EXPECT_NE(e.find(part), std::string::npos) << "error: '" << e << "', expected '" << part << "'";
  EXPECT_NE(e.find("campaign.json"), std::string::npos) << e;
}

}  // namespace

TEST(EvalCampaign, ParsesNormalisesAndRoundTrips) {
  const Campaign c = parse(valid());
  EXPECT_EQ(c.name, "c1");
  EXPECT_EQ(c.rollouts_per_cell, 3);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(c.duration_s, 1.5);
  EXPECT_EQ(c.execution.mode, "receding");  // the default
  ASSERT_EQ(c.cells.size(), 4u);
  // task-major, then backbone, then the conditions' order (T, P+)
  EXPECT_EQ(cell_label(c.cells[2]), "air_freshener_spray / act / T");
  EXPECT_EQ(c.cell("ball_throwing", "act", ExportCondition::PPlus).policy, "/base/p.pt");
  EXPECT_EQ(c.cell("ball_throwing", "act", ExportCondition::PPlus).dataset, "/base/ds");
  EXPECT_EQ(c.cell("ball_throwing", "act", ExportCondition::T).policy, "replay:ep-a");
  EXPECT_EQ(c.condition_of(ExportCondition::PPlus).mapping_uid, "map-1");
  EXPECT_THROW(c.cell("ball_throwing", "act", ExportCondition::PMinus), ConfigError);

  const Campaign back = parse_campaign(campaign_to_json(c), "stored", "/elsewhere");
  EXPECT_EQ(campaign_to_json(back), campaign_to_json(c));
}

TEST(EvalCampaign, NamesTheBadFieldOrCell) {
  json j = valid();
  j.erase("name");
  expect_error(j, "missing \"name\"");
  j = valid();
  j["name"] = "../x";
  expect_error(j, "name: '../x' is not a name");
  j = valid();
  j["tasks"] = json::array();
  expect_error(j, "tasks: expected a non-empty array");
  j = valid();
  j["backbones"] = {"act", "act"};
  expect_error(j, "backbones: 'act' is listed twice");
  j = valid();
  j["rollouts_per_cell"] = 0;
  expect_error(j, "rollouts_per_cell: must be 1..10000");
  j = valid();
  j["duration_s"] = "long";
  expect_error(j, "duration_s: expected a number");
  j = valid();
  j["rollout"] = 3;
  expect_error(j, "unknown field \"rollout\"");
  j = valid();
  j["conditions"][1]["condition"] = "P";
  expect_error(j, "conditions[1].condition: condition 'P' is not T, P- or P+");
  j = valid();
  j["conditions"][1].erase("mapping");
  expect_error(j, "conditions[1]: P+ needs \"mapping\"");
  j = valid();
  j["conditions"][0]["mapping"] = "map-1";
  expect_error(j, "conditions[0]: T (teleoperation data) goes through no mapping");
  j = valid();
  j["execution"] = {{"mode", "fast"}};
  expect_error(j, "execution.mode: 'fast': receding or ensemble");
}

TEST(EvalCampaign, NamesTheBadCell) {
  json j = valid();
  j["cells"].erase(3);
  expect_error(j, "no cell for air_freshener_spray / act / T");
  j = valid();
  j["cells"].push_back(j["cells"][0]);
  expect_error(j, "cells[4]: cell ball_throwing / act / T is given twice");
  j = valid();
  j["cells"][0]["task"] = "juggling";
  expect_error(j, "cells[0].task: 'juggling' is not one of the campaign's tasks");
  j = valid();
  j["cells"][1].erase("dataset");
  expect_error(j, "cells[1] (ball_throwing / act / P+): a TorchScript policy needs \"dataset\"");
  j = valid();
  j["cells"][2]["policy"] = "model.onnx";
  expect_error(j, "cells[2] (air_freshener_spray / act / P+).policy: 'model.onnx': expected");
  j = valid();
  j["cells"][0]["policy"] = 3;
  expect_error(j, "cells[0] (ball_throwing / act / T).policy: expected a string");
}

TEST(EvalCampaign, NotJsonIsAClearError) {
  try {
    parse_campaign("{\"name\": ", "campaign.json", "/");
    FAIL() << "parsed";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.json: not JSON"), std::string::npos);
  }
}
