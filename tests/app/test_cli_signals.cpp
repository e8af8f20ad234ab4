// Ctrl-C is a clean stop even though `seedumi` links libtorch, whose OpenBLAS
// threads start before main with every signal unblocked.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

// Starts `seedumi --data D args...` with output to a file; returns its pid.
pid_t spawn(const fs::path& data, const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* out = std::fopen(log.c_str(), "w");
    ::dup2(::fileno(out), 1);
    ::dup2(::fileno(out), 2);
    std::vector<std::string> all{SEEDUMI_CLI, "--data", data.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string read_all(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Waits until the log contains `text` (or the timeout passes).
bool wait_for(const fs::path& log, const std::string& text, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (read_all(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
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
  const pid_t pid = spawn(dir.path() / "data",
                          {"record", "--rig", "synthetic", "--seconds", "60", "--no-video"}, log);
  ASSERT_TRUE(wait_for(log, "started episode", std::chrono::seconds(60))) << read_all(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 0) << read_all(log);
  EXPECT_NE(read_all(log).find("complete"), std::string::npos) << read_all(log);
}

TEST(CliSignals, CtrlCDuringCalibrationCancelsWithExitCode130) {
  seedumi::test::TempDir dir;
  const fs::path log = dir.path() / "calibrate.log";
  const pid_t pid = spawn(dir.path() / "data", {"calibrate", "all", "--scale", "tiny"}, log);
  ASSERT_TRUE(wait_for(log, "[babbling]", std::chrono::seconds(120))) << read_all(log);
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << read_all(log);
  EXPECT_NE(read_all(log).find("interrupted"), std::string::npos) << read_all(log);
}
