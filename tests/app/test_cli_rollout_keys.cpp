// The keyboard e-stop of `seedumi rollout`, with the tool on a pseudo-terminal
// as an operator's shell would run it: `e` disables the hand at once, the
// rollout in progress ends e-stopped and is filed (exit status 4), and the
// terminal gets its settings back. Against the local openpi-protocol server
// (tests/drivers/policy/fake_policy_server.py) on the default scene.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "tests/app/support/cli_run.hpp"
#include "tests/app/support/cli_terminal.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

TEST(CliRolloutKeys, EOnTheTerminalEStopsTheRolloutAndFilesIt) {
  seedumi::test::TempDir dir;
  const fs::path server_log = dir.path() / "server.log";
  const pid_t server =
      spawn({"/usr/bin/python3",
             std::string(SEEDUMI_SOURCE_DIR) + "/tests/drivers/policy/fake_policy_server.py",
             "--horizon", "16", "--action-dim", "26"},
            server_log);
  ASSERT_TRUE(
      wait_for_log(server_log, "PORT ", std::chrono::seconds(20), std::chrono::milliseconds(20)));
  const std::string text = read_all(server_log);
  const std::string uri =
      "ws://127.0.0.1:" + std::to_string(std::stoi(text.substr(text.find("PORT ") + 5)));

  int master = -1;
  int slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  termios before{};
  ASSERT_EQ(::tcgetattr(slave, &before), 0);
  const fs::path log = dir.path() / "rollout.log";
  const fs::path data = dir.path() / "data";
  const pid_t pid = spawn_on_terminal(
      slave, data, {"--json", "rollout", "--policy", uri, "--duration-s", "60"}, log);
  ASSERT_TRUE(wait_for_log(log, "press e or Esc to e-stop", std::chrono::seconds(60),
                           std::chrono::milliseconds(50)))
      << read_all(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // into the rollout
  ASSERT_EQ(::write(master, "e", 1), 1);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::kill(server, SIGKILL);
  ::waitpid(server, nullptr, 0);
  const std::string out = read_all(log);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 4) << out;
  EXPECT_NE(out.find("E-STOP from the keyboard"), std::string::npos) << out;
  EXPECT_NE(out.find("e-stopped (e-stop)"), std::string::npos) << out;
  termios after{};
  ASSERT_EQ(::tcgetattr(slave, &after), 0);
  EXPECT_EQ(after.c_lflag, before.c_lflag) << "the terminal was left in raw mode";
  ::close(master);
  ::close(slave);
  // Filed: the episode is in the catalog, complete, with its e-stop noted.
  const auto list = json_of(run_cli(data, "--json list </dev/null"));
  ASSERT_TRUE(list.dump().find("e-stopped") != std::string::npos) << list.dump(2);
}
