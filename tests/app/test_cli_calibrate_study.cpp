// `seedumi calibrate study` end to end through the real CLI at a minimal configuration (tiny
// scale, its own few epochs: the figures say nothing here, the files and their shape do), and
// its bad arguments. The study's figures themselves are in docs/results/ (make.sh each).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

namespace {

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("seedumi-study-" + name + "-" + std::to_string(::getpid()));
}

// Runs one study into a fresh folder; its study.json, after checking every file is there.
nlohmann::json run_study(const std::string& name, const std::string& args) {
  const fs::path dir = scratch(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const RunResult r =
      run_cli(dir / "data", "calibrate study " + args + " --scale tiny --seed 3 --out '" +
                                (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"study.md", "study.csv", "study.json", "study.png"})
    EXPECT_GT(fs::file_size(dir / "out" / f), 100U) << f;
  const nlohmann::json j = nlohmann::json::parse(read_all(dir / "out" / "study.json"));
  EXPECT_EQ(fs::directory_iterator(dir / "out" / "runs") == fs::directory_iterator(), false);
  EXPECT_NE(read_all(dir / "out" / "study.md").find("| test |"), std::string::npos);
  fs::remove_all(dir);
  return j;
}

double ratio(const nlohmann::json& row, const char* key) {
  return row.at(key).get<double>();
}

TEST(CalibrateStudy, LeaveOneOutScoresTheLeftOutObjectOnTheTestSplit) {
  const nlohmann::json j = run_study("loo", "leave-one-out --objects rubber_ball");
  EXPECT_EQ(j["study"], "leave-one-out");
  ASSERT_EQ(j["rows"].size(), 1U) << j.dump(2);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["object"], "rubber_ball");
  EXPECT_EQ(row["split"], "test");
  EXPECT_EQ(row["paired_demos"], 4U);  // the other four objects, one grasp each
  EXPECT_DOUBLE_EQ(ratio(row, "goal_contact_ratio"), 0.7);
  EXPECT_GT(ratio(row, "p_minus_contact_rmse_rad"), 0.0);
  EXPECT_EQ(j["runs"][0]["unseen_objects"], nlohmann::json::array({"rubber_ball"}));
}

// A calibration object kept out and a data-file object in no calibration set: both evaluated
// only (the handle's demos are recorded and it is registered in the catalog from its file).
TEST(CalibrateStudy, UnseenObjectsAreEvaluatedOnly) {
  const nlohmann::json j = run_study("unseen", "unseen --objects marker_pen,screwdriver_handle");
  ASSERT_EQ(j["rows"].size(), 2U) << j.dump(2);
  EXPECT_EQ(j["rows"][0]["object"], "marker_pen");
  EXPECT_EQ(j["rows"][1]["object"], "screwdriver_handle");
  EXPECT_EQ(j["rows"][0]["paired_demos"], 4U);  // the four other calibration objects
  EXPECT_GT(ratio(j["rows"][1], "p_minus_contact_rmse_rad"), 0.0);
}

// Two runs of one study: other seeds, grasps and exoskeleton units, none shared.
TEST(CalibrateStudy, LabourRunsShareNoSeedsOrUnits) {
  const nlohmann::json j = run_study("labour", "labour --demos 5,10");
  ASSERT_EQ(j["rows"].size(), 2U) << j.dump(2);
  EXPECT_EQ(j["rows"][0]["paired_demos"], 5U);
  EXPECT_EQ(j["rows"][1]["paired_demos"], 10U);
  EXPECT_EQ(j["rows"][0]["object"], "calibration objects (mean)");
  const auto& a = j["runs"][0];
  const auto& b = j["runs"][1];
  EXPECT_NE(a["seed"], b["seed"]);
  EXPECT_NE(a["exo_units"]["human_seed"], b["exo_units"]["human_seed"]);
  EXPECT_NE(a["exo_units"]["robot_seed"], b["exo_units"]["robot_seed"]);
  for (const char* sa : {"train", "validation", "test"})
    for (const char* sb : {"train", "validation", "test"}) {
      const auto first_a = a["splits"][sa]["first"].get<std::uint64_t>();
      const auto end_a = first_a + a["splits"][sa]["count"].get<std::uint64_t>();
      const auto first_b = b["splits"][sb]["first"].get<std::uint64_t>();
      const auto end_b = first_b + b["splits"][sb]["count"].get<std::uint64_t>();
      EXPECT_TRUE(end_a <= first_b || end_b <= first_a) << sa << " vs " << sb;
    }
}

TEST(CalibrateStudy, BadArgumentsAreNamed) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  const std::string out = " --out '" + (dir / "out").string() + "'";
  const auto err_of = [&](const std::string& args) {
    const RunResult r = run_cli(dir / "data", "calibrate study " + args + out);
    EXPECT_NE(r.exit_code, 0) << args;
    return r.out + r.err;
  };
  EXPECT_NE(err_of("sideways").find("'sideways'"), std::string::npos);
  EXPECT_NE(err_of("unseen --objects teapot").find("unknown object 'teapot'"), std::string::npos);
  EXPECT_NE(err_of("unseen").find("--objects"), std::string::npos);
  EXPECT_NE(err_of("labour --demos 7").find("--demos 7"), std::string::npos);
  EXPECT_NE(err_of("labour").find("--demos"), std::string::npos);
  EXPECT_NE(err_of("leave-one-out --demos 5").find("--demos does not apply"), std::string::npos);
  EXPECT_NE(err_of("leave-one-out --scale paper").find("--scale 'paper'"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing ran, nothing was written
  fs::remove_all(dir);
}

// Ctrl-C stops the study after the current step: exit 130, and the folder says what was done
// (no run finished yet here) and that it was cancelled.
TEST(CalibrateStudy, CtrlCStopsAndKeepsTheFolder) {
  const fs::path dir = scratch("sigint");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  const pid_t pid = spawn_cli(dir / "data",
                              {"calibrate", "study", "labour", "--demos", "5,10", "--scale", "tiny",
                               "--out", (dir / "out").string()},
                              log);
  ASSERT_TRUE(wait_for_log(log, "run 1/2 (5 demos) [babbling]", std::chrono::seconds(120),
                           std::chrono::milliseconds(50)))
      << read_all(log);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_all(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_all(log);
  const nlohmann::json j = nlohmann::json::parse(read_all(dir / "out" / "study.json"));
  EXPECT_TRUE(j["cancelled"].get<bool>());
  EXPECT_EQ(j["rows"].size(), 0U);
  EXPECT_EQ(j["runs"].size(), 2U);  // the plan, each run marked not done
  EXPECT_FALSE(j["runs"][0]["done"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace
