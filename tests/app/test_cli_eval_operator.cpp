// `seedumi eval run FILE --rig sim`: an operator-paced campaign on the live sim rig (its robot
// driven externally, the stand-in for the real hand, arm and camera), on a pseudo-terminal as
// an operator's shell runs it. 1 task x 1 backbone x 1 condition x 2 rollouts of a replay
// policy (a recorded teleoperation demo's robot commands): Enter starts rollout 1, `s` labels
// it; `q` at the second prompt pauses; the next run asks only for rollout 2 of 2, `f` labels
// it; status and report read 1 success of 2 from the catalog's labels.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "tests/app/support/cli_run.hpp"
#include "tests/app/support/cli_terminal.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;
using nlohmann::json;

namespace {

constexpr auto kWait = std::chrono::seconds(90);
constexpr auto kPoll = std::chrono::milliseconds(50);

void write_campaign(const fs::path& file, const std::string& replay_uid, double duration_s = 1.5) {
  std::ofstream(file) << json{{"name", "live"},
                              {"tasks", {"ball_throwing"}},
                              {"backbones", {"replay"}},
                              {"conditions", {{{"condition", "T"}}}},
                              {"rollouts_per_cell", 2},
                              {"duration_s", duration_s},
                              {"cells",
                               {{{"task", "ball_throwing"},
                                 {"backbone", "replay"},
                                 {"condition", "T"},
                                 {"policy", "replay:" + replay_uid}}}}}
                             .dump(2);
}

// The replay's source: a 3 s teleoperation demo on the sim (robot commands and a fisheye with
// frames even on a loaded machine); its uid, empty (the test fails) when it could not be made.
std::string record_demo(const fs::path& data) {
  const auto demo = json_of(
      run_cli(data, "--json teleop --debug-sim-ideal-mapping --record --duration-s 3 </dev/null"));
  EXPECT_TRUE(demo.contains("episode")) << demo.dump(2);
  return demo.contains("episode") ? demo["episode"]["uid"].get<std::string>() : std::string();
}

// The campaign run on a fresh pty; the test types on `master`.
struct Terminal {
  int master = -1;
  int slave = -1;
  pid_t pid = -1;
  fs::path log;
  Terminal(const fs::path& data, const fs::path& campaign, const fs::path& log_file)
      : log(log_file) {
    EXPECT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
    pid = spawn_on_terminal(slave, data,
                            {"--json", "eval", "run", campaign.string(), "--rig", "sim"}, log);
  }
  ~Terminal() {
    ::close(master);
    ::close(slave);
  }
  bool wait_for(const std::string& text) const { return wait_for_log(log, text, kWait, kPoll); }
  void type(const char* keys) const {
    ASSERT_EQ(::write(master, keys, std::strlen(keys)), static_cast<ssize_t>(std::strlen(keys)));
  }
  int exit_status() const {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  json result() const {
    const std::string out = read_all(log);
    const auto at = out.rfind("\n{");
    return at == std::string::npos ? json::object() : json::parse(out.substr(at + 1));
  }
};

}  // namespace

TEST(CliEvalOperator, TypedLabelsAreTheCatalogsAndAPauseResumesWithTheMissingRollout) {
  seedumi::test::TempDir dir;
  const fs::path data = dir.path() / "data";
  const std::string demo_uid = record_demo(data);
  ASSERT_FALSE(demo_uid.empty());
  const fs::path campaign = dir.path() / "campaign.json";
  write_campaign(campaign, demo_uid);

  {  // Rollout 1 labelled success; a pause at the second prompt.
    const Terminal t(data, campaign, dir.path() / "run1.log");
    ASSERT_TRUE(t.wait_for("rollout 1 of 2 (campaign 0/2 done), then press Enter"))
        << read_all(t.log);
    t.type("\n");
    ASSERT_TRUE(t.wait_for("success or failure?")) << read_all(t.log);
    t.type("s");
    ASSERT_TRUE(t.wait_for("rollout 2 of 2 (campaign 1/2 done), then press Enter"))
        << read_all(t.log);
    t.type("q");
    EXPECT_EQ(t.exit_status(), 0) << read_all(t.log);
    const json r = t.result();
    EXPECT_EQ(r["end"], "paused") << read_all(t.log);
    EXPECT_EQ(r["filed"], 1);
    EXPECT_EQ(r["done"], 1);
    EXPECT_NE(read_all(t.log).find("running: Enter stops it, q pauses, press e or Esc"),
              std::string::npos);
  }
  auto status = json_of(run_cli(data, "eval status live --json"));
  EXPECT_EQ(status["done"], 1);
  ASSERT_EQ(status["cells"].size(), 1u);
  EXPECT_EQ(status["cells"][0]["successes"], 1);

  {  // Resumed: only the missing rollout, labelled failure.
    const Terminal t(data, campaign, dir.path() / "run2.log");
    ASSERT_TRUE(t.wait_for("then press Enter")) << read_all(t.log);
    EXPECT_NE(read_all(t.log).find("rollout 2 of 2 (campaign 1/2 done)"), std::string::npos)
        << read_all(t.log);
    t.type("\n");
    ASSERT_TRUE(t.wait_for("success or failure?")) << read_all(t.log);
    t.type("f");
    EXPECT_EQ(t.exit_status(), 0) << read_all(t.log);
    const json r = t.result();
    EXPECT_EQ(r["end"], "complete") << read_all(t.log);
    EXPECT_EQ(r["filed"], 1);
    EXPECT_EQ(r["done"], 2);
  }

  status = json_of(run_cli(data, "eval status live --json"));
  EXPECT_EQ(status["done"], 2);
  EXPECT_EQ(status["cells"][0]["successes"], 1);
  EXPECT_EQ(status["cells"][0]["failures"], 1);
  ASSERT_EQ(status["rollouts"].size(), 2u);
  for (const auto& roll : status["rollouts"]) {
    EXPECT_EQ(roll["end"], "completed");
    const auto e = json_of(run_cli(data, "--json inspect " + roll["episode"].get<std::string>()));
    EXPECT_EQ(e["catalog"]["kind"], "rollout") << e.dump(2);
    EXPECT_EQ(e["catalog"]["success"], roll["success"]) << e.dump(2);
    EXPECT_NE(e.dump().find("rollout_policy"), std::string::npos) << e.dump(2);
  }
  const fs::path out = dir.path() / "report";
  ASSERT_EQ(run_cli(data, "eval report live --out '" + out.string() + "'").exit_code, 0);
  const std::string csv = read_all(out / "report.csv");
  EXPECT_NE(csv.find("ball_throwing,replay,T,2,2,1,1,0,0.5000,"), std::string::npos) << csv;
}

// Keys during a rollout: q pauses (the rollout is filed cancelled and does not count), e is the
// e-stop (the hand disabled, the rollout filed e-stopped, exit 4); neither counts.
TEST(CliEvalOperator, PauseAndEStopDuringARolloutFileItWithoutCounting) {
  seedumi::test::TempDir dir;
  const fs::path data = dir.path() / "data";
  const std::string demo_uid = record_demo(data);
  ASSERT_FALSE(demo_uid.empty());
  const fs::path campaign = dir.path() / "campaign.json";
  write_campaign(campaign, demo_uid, 30.0);
  for (const char* key : {"q", "e"}) {
    const Terminal t(data, campaign, dir.path() / (std::string("run-") + key + ".log"));
    ASSERT_TRUE(t.wait_for("then press Enter")) << read_all(t.log);
    t.type("\n");
    ASSERT_TRUE(t.wait_for("running: Enter stops it")) << read_all(t.log);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the rollout
    t.type(key);
    const int status = t.exit_status();
    const json r = t.result();
    if (key[0] == 'q') {
      EXPECT_EQ(status, 0) << read_all(t.log);
      EXPECT_EQ(r["end"], "paused") << read_all(t.log);
    } else {
      EXPECT_EQ(status, 4) << read_all(t.log);
      EXPECT_EQ(r["end"], "e-stopped") << read_all(t.log);
      EXPECT_NE(read_all(t.log).find("E-STOP from the keyboard"), std::string::npos);
    }
    EXPECT_EQ(r["filed"], 1);
    EXPECT_EQ(r["done"], 0);
  }
  const auto status = json_of(run_cli(data, "eval status live --json"));
  ASSERT_EQ(status["rollouts"].size(), 2u);
  EXPECT_EQ(status["rollouts"][0]["end"], "cancelled");
  EXPECT_EQ(status["rollouts"][1]["end"], "e-stopped");
  for (const auto& roll : status["rollouts"]) EXPECT_FALSE(roll["counts"].get<bool>());
}

TEST(CliEvalOperator, WithoutATerminalTheOperatorModeSaysWhy) {
  seedumi::test::TempDir dir;
  const fs::path campaign = dir.path() / "campaign.json";
  write_campaign(campaign, "ep-none");
  const auto r =
      run_cli(dir.path() / "data", "eval run '" + campaign.string() + "' --rig sim </dev/null");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("stdin is not one"), std::string::npos) << r.err;
}
