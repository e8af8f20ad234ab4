// `seedumi collect --method teleop` end to end: a mapping made once by `calibrate all --scale
// tiny --save`, then condition-T demos through it on the task scenes, in lockstep. The episode
// is a teleoperation episode that names the mapping and carries the task fields the human
// method writes; its robot-side streams are complete; bad mapping choices are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/storage/episode_store.hpp"
#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using namespace seedumi;
using cli_test::RunResult;

namespace {

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-collect-teleop-" + std::to_string(::getpid()));
  return dir;
}

// `seedumi ARGS`, its stderr through a file beside the data folder.
RunResult run_cli(const std::string& args) {
  return cli_test::run(std::string(SEEDUMI_CLI) + " " + args, data_dir().string() + ".stderr");
}

std::string catalog_arg() {
  return " --catalog '" + data_dir().string() + "'";
}

class CliCollectTeleop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // A tiny mapping fails validation, so it is stored but never active: the catalog has a
    // mapping to name and none to default to.
    const RunResult r = run_cli("--data '" + data_dir().string() +
                                "' --json calibrate all --rig sim --scale tiny --save");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    uid_ = nlohmann::json::parse(r.out)["saved"]["uid"];
  }
  static void TearDownTestSuite() {
    fs::remove_all(data_dir());
    fs::remove(data_dir().string() + ".stderr");
  }
  static inline std::string uid_;
};

TEST_F(CliCollectTeleop, AnEpisodeNamesTheMappingAndCarriesTheTaskWithEveryFrame) {
  ASSERT_FALSE(uid_.empty());
  const RunResult r = run_cli(
      "--json collect --task ball --method teleop --episodes 1 --seed 3 "
      "--mapping " +
      uid_ + catalog_arg());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "teleop");
  EXPECT_EQ(j["mapping_uid"], uid_);
  EXPECT_EQ(j["episodes"], 1);
  EXPECT_EQ(j["latency"]["configured"]["hand_transport_delay_ms"], 2.0);
  EXPECT_EQ(j["latency"]["sample_to_command"]["count"], 9000);  // one command per human sample
  const auto& e = j["results"][0];
  EXPECT_EQ(e["dropped"], 0);
  EXPECT_EQ(e["frames"], 9 * 30 + 1);  // lockstep: every camera tick of the 9 s demo
  EXPECT_EQ(e["encoder_samples"], 9000);
  EXPECT_EQ(e["teleop"]["state"], "finished");
  EXPECT_EQ(e["teleop"]["stream_losses"], 0);
  EXPECT_EQ(e["detector"], "ball_in_basket");
  const std::string uid = e["uid"];

  Catalog catalog(data_dir() / "catalog.sqlite");
  const auto row = catalog.get_episode(uid);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->kind, EpisodeKind::Teleoperation);
  EXPECT_EQ(row->mapping_uid, uid_);
  EXPECT_EQ(row->task, "ball_throwing");
  ASSERT_TRUE(row->success.has_value());
  EXPECT_EQ(*row->success, e["success"].get<bool>());
  EXPECT_NE(row->notes.find("detector ball_in_basket"), std::string::npos) << row->notes;

  const EpisodeReader reader = EpisodeReader::open(data_dir() / row->relative_path / kEpisodeFile);
  const auto& header = reader.header().header;
  EXPECT_EQ(header.mapping_uid, uid_);
  EXPECT_EQ(header.kind, "teleoperation");
  EXPECT_EQ(header.extra.at("sim_task"), "ball");
  EXPECT_EQ(header.extra.at("sim_task_seed"), std::to_string(e["seed"].get<std::uint64_t>()));
  EXPECT_EQ(header.extra.at("sim_task_detector"), "ball_in_basket");
  const auto start = nlohmann::json::parse(header.extra.at("sim_task_start"));
  ASSERT_EQ(start.size(), 2u);
  EXPECT_EQ(start[0]["body"], "ball");
  for (const char* stream : {"robot_encoders", "robot_commands", "robot_joint_state"}) {
    ASSERT_TRUE(reader.has_stream(stream)) << stream;
    EXPECT_EQ(reader.stream(stream).rows, 9000u) << stream;
  }
  EXPECT_EQ(reader.stream("wrist_pose").rows, 9u * 200u);
  EXPECT_EQ(reader.stream("fisheye").rows, 9u * 30u + 1u);
  const auto events = reader.read_events("events", 0, reader.stream("events").rows);
  bool labelled = false;
  for (const auto& ev : events)
    labelled = labelled || (ev.kind == EventKind::Label &&
                            ev.text.find("detector ball_in_basket: ") != std::string::npos);
  EXPECT_TRUE(labelled);
}

TEST_F(CliCollectTeleop, TheSameSeedGivesTheSameStartAsTheHumanMethod) {
  const auto start_of = [](const std::string& method_args) {
    const RunResult r = run_cli("--json collect --task spray --episodes 1 --seed 11 --no-video " +
                                method_args + catalog_arg());
    EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
    const auto j = nlohmann::json::parse(r.out);
    Catalog catalog(data_dir() / "catalog.sqlite");
    const auto row = catalog.get_episode(j["results"][0]["uid"]);
    EXPECT_TRUE(row);
    const EpisodeReader reader =
        EpisodeReader::open(data_dir() / row->relative_path / kEpisodeFile);
    return reader.header().header.extra.at("sim_task_seed") + " " +
           reader.header().header.extra.at("sim_task_start");
  };
  const std::string first = start_of("--method teleop --mapping " + uid_);
  EXPECT_EQ(start_of("--method teleop --mapping " + uid_), first);
  EXPECT_EQ(start_of("--method human"), first);
}

// The refusals need no calibration: an empty catalog has no mapping at all.
class CliCollectTeleopRefusals : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove_all(empty_dir()); }
  static fs::path empty_dir() { return data_dir().string() + "-empty"; }
  static std::string empty_catalog() { return " --catalog '" + empty_dir().string() + "'"; }
  static std::size_t episodes() {
    if (!fs::exists(empty_dir() / "catalog.sqlite")) return 0;
    return Catalog(empty_dir() / "catalog.sqlite").list_episodes().size();
  }
};

TEST_F(CliCollectTeleopRefusals, WithoutAnActiveMappingItSaysHowToMakeOne) {
  const RunResult r =
      run_cli("collect --task ball --method teleop --episodes 1 --no-video" + empty_catalog());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no active mapping"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seedumi calibrate all"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--mapping"), std::string::npos) << r.err;
  EXPECT_EQ(episodes(), 0u);
}

TEST_F(CliCollectTeleopRefusals, AnUnknownMappingIsNamed) {
  const RunResult r = run_cli(
      "collect --task ball --method teleop --mapping no-such-mapping --no-video" + empty_catalog());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such-mapping"), std::string::npos) << r.err;
  EXPECT_EQ(episodes(), 0u);
}

TEST_F(CliCollectTeleopRefusals, TheIdealDebugMappingIsRefused) {
  const RunResult r =
      run_cli("collect --task ball --method teleop --mapping ideal --no-video" + empty_catalog());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--mapping ideal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("debug"), std::string::npos) << r.err;
  EXPECT_EQ(episodes(), 0u);
}

}  // namespace
