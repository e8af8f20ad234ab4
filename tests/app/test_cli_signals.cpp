// Ctrl-C is a clean stop even though `seedumi` links libtorch, whose OpenBLAS
// threads start before main with every signal unblocked.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "tests/app/support/cli_run.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

namespace {

// Waits until the log contains `text` (or the timeout passes).
bool wait_for(const fs::path& log, const std::string& text, std::chrono::seconds timeout) {
  return wait_for_log(log, text, timeout, std::chrono::milliseconds(50));
}

int exit_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by signal "
                                 << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(CliSignals, CtrlCDuringRecordClosesTheEpisodeCompletely) {
  seedumi::test::TempDir dir;
  const fs::path log = dir.path() / "record.log";
  const pid_t pid = spawn_cli(
      dir.path() / "data", {"record", "--rig", "synthetic", "--seconds", "60", "--no-video"}, log);
  ASSERT_TRUE(wait_for(log, "started episode", std::chrono::seconds(60))) << read_all(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 0) << read_all(log);
  EXPECT_NE(read_all(log).find("complete"), std::string::npos) << read_all(log);
}

TEST(CliSignals, CtrlCDuringCalibrationCancelsWithExitCode130) {
  seedumi::test::TempDir dir;
  const fs::path log = dir.path() / "calibrate.log";
  const pid_t pid = spawn_cli(dir.path() / "data", {"calibrate", "all", "--scale", "tiny"}, log);
  ASSERT_TRUE(wait_for(log, "[babbling]", std::chrono::seconds(120))) << read_all(log);
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << read_all(log);
  EXPECT_NE(read_all(log).find("interrupted"), std::string::npos) << read_all(log);
}
