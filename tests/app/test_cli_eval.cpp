// `seedumi eval` end to end on the sim: a campaign of 2 tasks x 1 backbone x
// 2 conditions x 3 rollouts, T a replay policy and P+ a TorchScript one (a
// tiny module written here with libtorch's C++ API), interrupted with Ctrl-C,
// killed with SIGKILL, resumed to the end; then labels set with `seedumi
// label` and the status and report checked against the catalog's rollouts.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <torch/script.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "tests/app/support/cli_run.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;
using nlohmann::json;

namespace {

// forward(image, state) -> [1, 16, 26]: the joints held where they are (state = action
// through unit statistics), the wrist part the image's brightness.
void write_policy(const fs::path& file) {
  torch::jit::Module m("HoldPolicy");
  m.define(R"(
def forward(self, image, state):
    b = state.size(0)
    brightness = image.mean(dim=[1, 2, 3]).unsqueeze(1)
    row = torch.cat([state, brightness.expand(b, 6)], dim=1)
    return row.unsqueeze(1).repeat(1, 16, 1)
)");
  m.save(file.string());
}

// An exported dataset's contract (manifest.json) and statistics (meta/stats.json).
void write_dataset(const fs::path& dir) {
  fs::create_directories(dir / "meta");
  std::ofstream(dir / "manifest.json") << json{{"format", "lerobot"},
                                               {"condition", "P+"},
                                               {"options",
                                                {{"mapping_uid", "map-1"},
                                                 {"fps", 30},
                                                 {"image_size", {64, 64}},
                                                 {"wrist_rotation", "axis_angle"},
                                                 {"wrist_frame", "absolute"},
                                                 {"wrist_in_observation", false},
                                                 {"action_timing", "next_tick"},
                                                 {"image_projection", {{"kind", "fisheye"}}}}}};
  json stats{
      {"observation.state",
       {{"mean", json(std::vector<double>(20, 0.0))}, {"std", json(std::vector<double>(20, 1.0))}}},
      {"action",
       {{"mean", json(std::vector<double>(26, 0.0))},
        {"std", json(std::vector<double>(26, 1.0))}}}};
  std::ofstream(dir / "meta" / "stats.json") << stats;
}

void write_campaign(const fs::path& file, const std::string& replay_uid) {
  json cells = json::array();
  for (const char* task : {"ball_throwing", "air_freshener_spray"}) {
    cells.push_back({{"task", task},
                     {"backbone", "hold"},
                     {"condition", "T"},
                     {"policy", "replay:" + replay_uid}});
    cells.push_back({{"task", task},
                     {"backbone", "hold"},
                     {"condition", "P+"},
                     {"policy", "hold.pt"},
                     {"dataset", "ds"}});  // relative to the file
  }
  std::ofstream(file) << json{
      {"name", "e2e"},
      {"tasks", {"ball_throwing", "air_freshener_spray"}},
      {"backbones", {"hold"}},
      {"conditions", {{{"condition", "T"}}, {{"condition", "P+"}, {"mapping", "map-1"}}}},
      {"rollouts_per_cell", 3},
      {"seed", 3},
      {"duration_s", 1.0},
      {"cells", cells}}.dump(2);
}

int exit_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string label_of(const json& success) {
  if (success.is_null()) return "none";
  return success.get<bool>() ? "success" : "failure";
}

}  // namespace

TEST(CliEval, InterruptedKilledAndResumedCampaignReportsTheCatalogsLabels) {
  seedumi::test::TempDir dir;
  const fs::path data = dir.path() / "data";
  write_policy(dir.path() / "hold.pt");
  write_dataset(dir.path() / "ds");
  // The replay cell's source: one TorchScript rollout.
  const auto first = json_of(run_cli(data, "--json rollout --policy '" +
                                               (dir.path() / "hold.pt").string() + "' --dataset '" +
                                               (dir.path() / "ds").string() + "' --duration-s 1"));
  ASSERT_EQ(first["results"].size(), 1u);
  const std::string source = first["results"][0]["uid"];
  const fs::path campaign = dir.path() / "campaign.json";
  write_campaign(campaign, source);

  // Ctrl-C after the second rollout: the one in progress is filed as cancelled, exit 130.
  const fs::path log1 = dir.path() / "run1.log";
  pid_t pid = spawn_cli(data, {"eval", "run", campaign.string()}, log1);
  ASSERT_TRUE(
      wait_for_log(log1, "[2/12]", std::chrono::seconds(120), std::chrono::milliseconds(20)))
      << read_all(log1);
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << read_all(log1);
  EXPECT_NE(read_all(log1).find("cancelled"), std::string::npos) << read_all(log1);

  // SIGKILL a resumed run part way: nothing but the catalog survives.
  const fs::path log2 = dir.path() / "run2.log";
  pid = spawn_cli(data, {"eval", "run", campaign.string()}, log2);
  ASSERT_TRUE(
      wait_for_log(log2, "[5/12]", std::chrono::seconds(120), std::chrono::milliseconds(20)))
      << read_all(log2);
  ::kill(pid, SIGKILL);
  EXPECT_EQ(exit_status(pid), 128 + SIGKILL);
  const auto mid = json_of(run_cli(data, "eval status e2e --json"));
  EXPECT_GE(mid["done"].get<int>(), 5);
  EXPECT_LT(mid["done"].get<int>(), 12);

  // The last run does only what is missing.
  const auto last = json_of(run_cli(data, "--json eval run '" + campaign.string() + "'"));
  EXPECT_EQ(last["end"], "complete");
  EXPECT_EQ(last["done"], 12);
  EXPECT_EQ(last["filed"].get<int>(), 12 - mid["done"].get<int>());

  // Labels, set as an operator would; the report must read them from the catalog.
  auto status = json_of(run_cli(data, "eval status e2e --json"));
  ASSERT_EQ(status["cells"].size(), 4u);
  std::map<std::string, int> counted_per_cell;
  int labelled = 0, cancelled = 0;
  for (const auto& r : status["rollouts"]) {
    if (r["end"] == "cancelled") {
      ++cancelled;
      EXPECT_FALSE(r["counts"].get<bool>());
    }
    if (!r["counts"].get<bool>()) continue;
    ++counted_per_cell[r["task"].get<std::string>() + r["condition"].get<std::string>()];
    // ball_throwing: T 1 of 3, P+ 3 of 3; air_freshener_spray: T 0 of 2 and one unlabelled.
    std::string label;
    const int n =
        counted_per_cell[r["task"].get<std::string>() + r["condition"].get<std::string>()];
    if (r["task"] == "ball_throwing")
      label = r["condition"] == "P+" || n == 1 ? "success" : "failure";
    if (r["task"] == "air_freshener_spray" && r["condition"] == "T") label = n < 3 ? "failure" : "";
    if (label.empty()) continue;
    ASSERT_EQ(run_cli(data, "label " + r["episode"].get<std::string>() + " " + label).exit_code, 0);
    ++labelled;
  }
  EXPECT_GE(cancelled, 1);
  EXPECT_EQ(labelled, 8);
  for (const auto& [cell, n] : counted_per_cell) EXPECT_EQ(n, 3) << cell;

  status = json_of(run_cli(data, "eval status e2e --json"));
  std::map<std::string, json> cells;
  for (const auto& c : status["cells"])
    cells[c["task"].get<std::string>() + " " + c["condition"].get<std::string>()] = c;
  EXPECT_EQ(cells["ball_throwing T"]["successes"], 1);
  EXPECT_EQ(cells["ball_throwing T"]["failures"], 2);
  EXPECT_EQ(cells["ball_throwing P+"]["successes"], 3);
  EXPECT_EQ(cells["air_freshener_spray T"]["failures"], 2);
  EXPECT_EQ(cells["air_freshener_spray T"]["unlabelled"], 1);
  EXPECT_EQ(cells["air_freshener_spray P+"]["unlabelled"], 3);
  EXPECT_TRUE(cells["air_freshener_spray P+"]["rate"].is_null());
  // Every counted rollout's label is its episode's in the catalog.
  for (const auto& r : status["rollouts"]) {
    const auto e = json_of(run_cli(data, "--json inspect " + r["episode"].get<std::string>()));
    if (r["counts"].get<bool>()) EXPECT_EQ(e["catalog"]["status"], "complete") << e.dump();
    EXPECT_EQ(label_of(r["success"]), label_of(e["catalog"]["success"])) << e.dump();
  }

  const fs::path out = dir.path() / "report";
  ASSERT_EQ(run_cli(data, "eval report e2e --out '" + out.string() + "'").exit_code, 0);
  const std::string csv = read_all(out / "report.csv");
  EXPECT_NE(csv.find("ball_throwing,hold,T,3,3,1,2,0,0.3333,0.0615,0.7923"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("ball_throwing,hold,P+,3,3,3,0,0,1.0000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("air_freshener_spray,hold,T,3,3,0,2,1,0.0000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("air_freshener_spray,hold,P+,3,3,0,0,3,,"), std::string::npos) << csv;
  EXPECT_GT(fs::file_size(out / "report.png"), 1000u);
  EXPECT_NE(read_all(out / "report.md").find("| ball_throwing | 1/3 0.333 [0.061, 0.792]"),
            std::string::npos)
      << read_all(out / "report.md");
}

TEST(CliEval, ABadCampaignNamesTheFieldAndAnUnknownOneIsListed) {
  seedumi::test::TempDir dir;
  const fs::path file = dir.path() / "bad.json";
  std::ofstream(file) << R"({"name": "x", "tasks": ["ball_throwing"], "backbones": ["a"],
    "conditions": [{"condition": "P+"}], "cells": []})";
  const auto r = run_cli(dir.path() / "data", "eval run '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json: conditions[0]: P+ needs \"mapping\""), std::string::npos)
      << r.err;
  const auto s = run_cli(dir.path() / "data", "eval status nope");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("no campaign 'nope'"), std::string::npos) << s.err;
}
