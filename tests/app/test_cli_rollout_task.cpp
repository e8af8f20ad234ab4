// `seedumi rollout --task` end to end: a replay of a collected human demo
// (replay:UID, its hand commands through the sim's ideal inverse) rolled out
// on the demo's task with the demo's seed starts from the demo's randomised
// start, is judged by the task's detector (events, header, catalog success
// label) and records the policy; another seed starts the objects elsewhere;
// bad combinations are clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/episode/episode_reader.hpp"
#include "core/storage/episode_store.hpp"
#include "tests/app/support/cli_run.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi;
using namespace seedumi::cli_test;

namespace {

// stdin from /dev/null: no keyboard watch on the terminal the tests were started from.
nlohmann::json cli_json(const fs::path& data, const std::string& args) {
  return json_of(run_cli(data, "--json " + args + " </dev/null"));
}

struct Demo {
  std::string uid;
  std::uint64_t seed = 0;
};

Demo collect_demo(const fs::path& data, const std::string& task, int seed) {
  const auto j = cli_json(data, "collect --task " + task + " --method human --episodes 1 --seed " +
                                    std::to_string(seed));
  EXPECT_EQ(j["results"].size(), 1u);
  if (j["results"].size() != 1u) return {};
  return {j["results"][0]["uid"].get<std::string>(), j["results"][0]["seed"].get<std::uint64_t>()};
}

nlohmann::json inspect(const fs::path& data, const std::string& uid) {
  return cli_json(data, "inspect " + uid);
}

bool has_label(const fs::path& folder, const std::string& text) {
  const EpisodeReader reader = EpisodeReader::open(folder / kEpisodeFile);
  for (const auto& ev : reader.read_events("events", 0, reader.stream("events").rows))
    if (ev.kind == EventKind::Label && ev.text.find(text) != std::string::npos) return true;
  return false;
}

// The rollout's verdict is the detector's, and it is in the events and the catalog.
void expect_judged(const fs::path& data, const nlohmann::json& r, const std::string& detector) {
  ASSERT_TRUE(r["verdict"].is_object()) << r.dump(2);
  EXPECT_EQ(r["verdict"]["detector"], detector);
  const bool success = r["verdict"]["success"].get<bool>();
  EXPECT_TRUE(has_label(r["folder"].get<std::string>(),
                        "detector " + detector + ": " + (success ? "success" : "failure")));
  const auto row = inspect(data, r["uid"]);
  EXPECT_EQ(row["catalog"]["kind"], "rollout");
  EXPECT_EQ(row["catalog"]["success"], success);
  EXPECT_NE(
      row["catalog"]["notes"].get<std::string>().find("success label by detector " + detector),
      std::string::npos);
  EXPECT_EQ(row["metadata"]["extra"]["sim_task_detector"], detector);
}

double distance_m(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The arm followed the replayed wrist: the rollout's wrist_pose (the arm's flange) against the
// demo's (the operator's tracked wrist) at the same sim time. Both start at the same pose; the arm
// lags its target by its time constant and delay (~0.1 s), so they differ by what the wrist
// moves in that time, centimetres, where a wrong frame or a fixed arm is off by the whole path.
void expect_arm_followed(const fs::path& rollout, const fs::path& demo) {
  const EpisodeReader r = EpisodeReader::open(rollout / kEpisodeFile);
  const EpisodeReader d = EpisodeReader::open(demo / kEpisodeFile);
  const auto arm = r.read_poses("wrist_pose", 0, r.stream("wrist_pose").rows);
  const auto wrist = d.read_poses("wrist_pose", 0, d.stream("wrist_pose").rows);
  ASSERT_GT(arm.size(), 100u);
  ASSERT_GT(wrist.size(), 100u);
  double sum_m = 0.0;
  double path_m = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < arm.size(); ++i) {
    while (j + 1 < wrist.size() && wrist[j + 1].t.device_ns <= arm[i].t.device_ns) ++j;
    sum_m += distance_m(arm[i].position_m, wrist[j].position_m);
    if (i > 0) path_m += distance_m(arm[i].position_m, arm[i - 1].position_m);
  }
  const double mean_m = sum_m / static_cast<double>(arm.size());
  EXPECT_GT(path_m, 0.10) << "the arm hardly moved";
  EXPECT_LT(mean_m, 0.25 * path_m)
      << "mean " << mean_m << " m off the demo's wrist, path " << path_m << " m";
  EXPECT_LT(distance_m(arm.front().position_m, wrist.front().position_m), 0.005);
}

}  // namespace

TEST(CliRolloutTask, AReplayedBallDemoStartsWhereTheDemoDidAndIsJudged) {
  seedumi::test::TempDir dir;
  const fs::path data = dir.path() / "data";
  const Demo demo = collect_demo(data, "ball", 5);
  ASSERT_FALSE(demo.uid.empty());

  const auto j = cli_json(data, "rollout --task ball --policy replay:" + demo.uid +
                                    " --mapping sim-ideal-debug --seed 5");
  ASSERT_EQ(j["results"].size(), 1u);
  EXPECT_EQ(j["kind"], "replay");
  EXPECT_EQ(j["sim_task"], "ball");
  const auto& r = j["results"][0];
  EXPECT_NE(r["end"], "policy stopped") << r.dump(2);
  EXPECT_EQ(r["sim_task"], "ball");
  EXPECT_EQ(r["task_seed"].get<std::uint64_t>(), demo.seed);
  EXPECT_EQ(r["dropped"], 0);
  EXPECT_GT(r["policy_steps"].get<int>(), 0);
  expect_judged(data, r, "ball_in_basket");
  expect_arm_followed(r["folder"].get<std::string>(),
                      inspect(data, demo.uid)["folder"].get<std::string>());

  const auto want = inspect(data, demo.uid)["metadata"]["extra"];
  const auto got = inspect(data, r["uid"])["metadata"];
  EXPECT_EQ(got["task"], "ball_throwing");
  EXPECT_EQ(got["extra"]["sim_task"], "ball");
  EXPECT_EQ(got["extra"]["sim_task_seed"], want["sim_task_seed"]);
  EXPECT_EQ(got["extra"]["sim_task_start"], want["sim_task_start"]);
  const auto policy = nlohmann::json::parse(got["extra"]["rollout_policy"].get<std::string>());
  EXPECT_EQ(policy["policy_id"], "replay:" + demo.uid);
  EXPECT_EQ(policy["checkpoint_hash"], demo.uid);
  EXPECT_EQ(policy["mapping"], "sim-ideal-debug");

  // Another seed: the objects start elsewhere.
  const auto other = cli_json(data, "rollout --task ball --policy replay:" + demo.uid +
                                        " --mapping sim-ideal-debug --seed 6");
  ASSERT_EQ(other["results"].size(), 1u);
  EXPECT_NE(other["results"][0]["task_seed"].get<std::uint64_t>(), demo.seed);
  EXPECT_NE(other["results"][0]["start"], r["start"]);
  EXPECT_NE(inspect(data, other["results"][0]["uid"])["metadata"]["extra"]["sim_task_start"],
            want["sim_task_start"]);
}

TEST(CliRolloutTask, AReplayedSprayDemoIsJudgedBySprayPress) {
  seedumi::test::TempDir dir;
  const fs::path data = dir.path() / "data";
  const Demo demo = collect_demo(data, "spray", 3);
  ASSERT_FALSE(demo.uid.empty());
  const auto j = cli_json(data, "rollout --task spray --policy replay:" + demo.uid +
                                    " --mapping sim-ideal-debug --seed 3");
  ASSERT_EQ(j["results"].size(), 1u);
  const auto& r = j["results"][0];
  EXPECT_EQ(r["task_seed"].get<std::uint64_t>(), demo.seed);
  EXPECT_EQ(r["start"].size(), 1u);
  expect_judged(data, r, "spray_press");
  EXPECT_EQ(j["successes"].get<int>(), r["verdict"]["success"].get<bool>() ? 1 : 0);

  // A human demo has no robot_commands: its replay needs a mapping, said so.
  const auto no_mapping =
      run_cli(data, "rollout --task spray --policy replay:" + demo.uid + " </dev/null");
  EXPECT_NE(no_mapping.exit_code, 0);
  EXPECT_NE(no_mapping.err.find("--mapping"), std::string::npos) << no_mapping.err;
  // The task sets the duration.
  const auto duration =
      run_cli(data, "rollout --task spray --duration-s 2 --policy replay:" + demo.uid +
                        " --mapping sim-ideal-debug </dev/null");
  EXPECT_NE(duration.exit_code, 0);
  EXPECT_NE(duration.err.find("the task sets the duration"), std::string::npos) << duration.err;
}
