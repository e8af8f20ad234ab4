// `seedumi rollout` end to end against the local openpi-protocol server
// (tests/drivers/policy/fake_policy_server.py): a recorded rollout with the
// server's metadata, a replay of it, Ctrl-C ending the rollout in progress
// (exit 130, the episode filed), the server dying mid-rollout (exit 3, the
// reason shown) and a bad --policy.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "tests/app/support/cli_run.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

namespace {

class Server {
 public:
  explicit Server(const fs::path& log) {
    pid_ = spawn({"/usr/bin/python3",
                  std::string(SEEDUMI_SOURCE_DIR) + "/tests/drivers/policy/fake_policy_server.py",
                  "--horizon", "16", "--action-dim", "26"},
                 log);
    EXPECT_TRUE(
        wait_for_log(log, "PORT ", std::chrono::seconds(20), std::chrono::milliseconds(20)));
    const std::string text = read_all(log);
    port_ = std::stoi(text.substr(text.find("PORT ") + 5));
  }
  ~Server() { kill(); }
  std::string uri() const { return "ws://127.0.0.1:" + std::to_string(port_); }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

int exit_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(CliRollout, RecordsARolloutAndReplaysIt) {
  seedumi::test::TempDir dir;
  Server server(dir.path() / "server.log");
  const fs::path data = dir.path() / "data";
  const auto j = json_of(run_cli(data, "--json rollout --policy " + server.uri() +
                                           " --task ball_throwing --condition T --duration-s 1"));
  ASSERT_EQ(j["results"].size(), 1u);
  EXPECT_EQ(j["kind"], "openpi");
  EXPECT_EQ(j["checkpoint_hash"], "fake-0001");
  EXPECT_EQ(j["results"][0]["end"], "completed");
  EXPECT_GE(j["results"][0]["inferences"].get<int>(), 3);
  EXPECT_EQ(j["results"][0]["dropped"], 0);
  const std::string uid = j["results"][0]["uid"];

  const auto r =
      json_of(run_cli(data, "--json rollout --policy replay:" + uid + " --duration-s 1"));
  EXPECT_EQ(r["kind"], "replay");
  EXPECT_EQ(r["results"][0]["end"], "completed");
}

TEST(CliRollout, CtrlCEndsTheRolloutInProgress) {
  seedumi::test::TempDir dir;
  Server server(dir.path() / "server.log");
  const fs::path log = dir.path() / "rollout.log";
  const pid_t pid = spawn_cli(dir.path() / "data",
                              {"rollout", "--policy", server.uri(), "--duration-s", "60"}, log);
  ASSERT_TRUE(wait_for_log(log, "rollout: openpi policy", std::chrono::seconds(60),
                           std::chrono::milliseconds(50)))
      << read_all(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << read_all(log);
  EXPECT_NE(read_all(log).find("[1/1]"), std::string::npos) << read_all(log);
  EXPECT_NE(read_all(log).find("cancelled"), std::string::npos) << read_all(log);
}

TEST(CliRollout, AServerDyingMidRolloutStopsItWithTheReason) {
  seedumi::test::TempDir dir;
  Server server(dir.path() / "server.log");
  const fs::path log = dir.path() / "rollout.log";
  const pid_t pid = spawn_cli(dir.path() / "data",
                              {"rollout", "--policy", server.uri(), "--duration-s", "60"}, log);
  ASSERT_TRUE(wait_for_log(log, "rollout: openpi policy", std::chrono::seconds(60),
                           std::chrono::milliseconds(50)))
      << read_all(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  server.kill();
  EXPECT_EQ(exit_status(pid), 3) << read_all(log);
  const std::string text = read_all(log);
  EXPECT_NE(text.find("policy stopped"), std::string::npos) << text;
  EXPECT_NE(text.find("disconnected"), std::string::npos) << text;
}

TEST(CliRollout, ABadPolicyIsAClearError) {
  seedumi::test::TempDir dir;
  const auto r = run_cli(dir.path() / "data", "rollout --policy model.onnx");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("expected ws://HOST:PORT, FILE.pt or replay:UID"), std::string::npos)
      << r.err;
  const auto t = run_cli(dir.path() / "data", "rollout --policy policy.pt");
  EXPECT_NE(t.exit_code, 0);
  EXPECT_NE(t.err.find("--dataset"), std::string::npos) << t.err;
}
