// seedumi-calibrate calibrate replay, parsed and run as calibrate_main.cpp does.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/cli/cmd_calibrate_replay.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/errors.hpp"
#include "tests/app/pipelines/calibration/paired_replay_test_data.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;

namespace {

class CalibrateReplayCli : public ::testing::Test {
 protected:
  CalibrateReplayCli() {
    root_.ensure_writable();
    Catalog catalog(root_.catalog_path());
    human_ = test::record_human_episode(root_, catalog, {}, 7);
  }

  // Returns the exit code; stdout in out_.
  int run(std::vector<std::string> args) {
    CLI::App app{"test"};
    app.require_subcommand(1);
    cli::GlobalOptions global;
    app.add_option("--data", global.data_dir);
    app.add_flag("--json", global.json);
    auto* calibrate = app.add_subcommand("calibrate");
    cli::Runner runner;
    cli::add_calibrate_replay_command(*calibrate, runner);
    args.insert(args.begin(), {"seedumi-calibrate", "--data", root_.path().string()});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
    testing::internal::CaptureStdout();
    int rc = -1;
    try {
      rc = runner(global);
    } catch (...) {
      out_ = testing::internal::GetCapturedStdout();
      throw;
    }
    out_ = testing::internal::GetCapturedStdout();
    return rc;
  }

  test::TempDir dir_{"calibrate-replay-cli"};
  DataRoot root_{dir_.path() / "data"};
  std::string human_;
  std::string out_;
};

TEST_F(CalibrateReplayCli, ReplaysThroughThePolynomialAndPrintsJson) {
  const auto poly = dir_.path() / "poly-cli.json";
  test::write_identity_polynomial(poly);
  ASSERT_EQ(run({"calibrate", "replay", "--polynomial", poly.string(), "--json", human_}), 0);
  const auto j = nlohmann::json::parse(out_);
  ASSERT_EQ(j["replay_uids"].size(), 1U);
  EXPECT_EQ(j["mapping_uid"], "poly-cli");
  EXPECT_EQ(j["replays"][0]["ticks"], 2000);
  EXPECT_EQ(j["replays"][0]["end"], "complete");
  Catalog catalog(root_.catalog_path());
  const auto link = catalog.source_of(j["replay_uids"][0].get<std::string>());
  ASSERT_TRUE(link);
  EXPECT_EQ(link->human_uid, human_);
}

TEST_F(CalibrateReplayCli, DefaultsToTheNewestArtifactUnderMappings) {
  test::write_tiny_artifact(root_.path() / "mappings" / "f0-old", kDefaultReplayHistoryK);
  test::write_tiny_artifact(root_.path() / "mappings" / "f0-new", kDefaultReplayHistoryK);
  ASSERT_EQ(run({"calibrate", "replay", human_}), 0);
  // Plain output: one uid a line.
  ASSERT_FALSE(out_.empty());
  const std::string uid = out_.substr(0, out_.find('\n'));
  Catalog catalog(root_.catalog_path());
  EXPECT_EQ(catalog.get_episode(uid)->mapping_uid, "f0-new");
}

TEST_F(CalibrateReplayCli, BadInputIsAConfigErrorNamingIt) {
  const auto poly = dir_.path() / "poly-cli.json";
  test::write_identity_polynomial(poly);
  try {
    run({"calibrate", "replay", "--polynomial", poly.string(), "ep-unknown"});
    FAIL() << "accepted an unknown uid";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ep-unknown"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run({"calibrate", "replay", human_}), ConfigError);  // no mapping anywhere
  EXPECT_THROW(run({"calibrate", "replay", "--polynomial", poly.string(), "--mapping",
                    dir_.path().string(), human_}),
               ConfigError);
  Catalog catalog(root_.catalog_path());
  EXPECT_TRUE(catalog.replays_of(human_).empty());
}

}  // namespace
