#pragma once
// Running the real `seedumi` executable from an end-to-end test: one process per command, its
// stdout captured, its stderr through a file, in a data folder of the test's own; or started in
// the background with its output in a log, to be signalled once the log says it got going.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace seedumi::cli_test {

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout only, unless the command redirects stderr into it
  std::string err;
};

inline std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` through the shell as given (with its own redirections): stdout and exit code.
inline RunResult run_shell(const std::string& command) {
  RunResult r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs `command` through the shell; stderr lands in `stderr_file` and comes back in err.
inline RunResult run(const std::string& command, const std::filesystem::path& stderr_file) {
  RunResult r = run_shell(command + " 2>'" + stderr_file.string() + "'");
  r.err = read_all(stderr_file);
  return r;
}

// The shell command line `seedumi --data DATA ARGS`.
inline std::string cli_command(const std::filesystem::path& data, const std::string& args) {
  return std::string(SEEDUMI_CLI) + " --data '" + data.string() + "' " + args;
}

// Runs `seedumi --data DATA ARGS`, its stderr through DATA.stderr.
inline RunResult run_cli(const std::filesystem::path& data, const std::string& args) {
  return run(cli_command(data, args), data.string() + ".stderr");
}

// The command's JSON output; a failed command fails the test with its stderr.
inline nlohmann::json json_of(const RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return nlohmann::json::object();
  return nlohmann::json::parse(r.out);
}

inline std::string sim_grasp_rig(const std::string& object) {
  return (std::filesystem::path(SEEDUMI_SOURCE_DIR) / "resources" / "rigs" /
          ("sim-grasp-" + object + ".json"))
      .string();
}

// A python script from tests/app/export/, run with Debian's python3; its stdout parsed as JSON.
inline nlohmann::json python_json(const std::string& script, const std::string& args,
                                  const std::filesystem::path& stderr_file) {
  const RunResult r = run("/usr/bin/python3 '" + std::string(SEEDUMI_SOURCE_DIR) +
                              "/tests/app/export/" + script + "' " + args,
                          stderr_file);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  if (r.exit_code != 0) return nlohmann::json::object();
  return nlohmann::json::parse(r.out);
}

// tests/app/export/check_dataset.py: what a trainer's own kind of reader sees in `dataset`.
inline nlohmann::json check_dataset(const std::string& format, const std::filesystem::path& dataset,
                                    const std::filesystem::path& stderr_file) {
  return python_json("check_dataset.py", format + " '" + dataset.string() + "'", stderr_file);
}

// A Parquet file as DuckDB reads it (tests/core/parquet/read_parquet.mjs, which needs
// `npm ci` in tests/core/parquet): its columns and rows as JSON.
inline nlohmann::json duckdb_json(const std::filesystem::path& parquet,
                                  const std::filesystem::path& stderr_file) {
  const RunResult r = run("node '" + std::string(SEEDUMI_SOURCE_DIR) +
                              "/tests/core/parquet/read_parquet.mjs' '" + parquet.string() + "'",
                          stderr_file);
  EXPECT_EQ(r.exit_code, 0) << r.err << " (npm ci in tests/core/parquet)";
  if (r.exit_code != 0) return nlohmann::json::object();
  return nlohmann::json::parse(r.out);
}

// Starts `argv` (argv[0] a path) in the background, stdout and stderr into `log`; returns its pid.
inline pid_t spawn(std::vector<std::string> argv, const std::filesystem::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* out = std::fopen(log.c_str(), "w");
    ::dup2(::fileno(out), 1);
    ::dup2(::fileno(out), 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

// `seedumi --data DATA ARGS...` in the background.
inline pid_t spawn_cli(const std::filesystem::path& data, const std::vector<std::string>& args,
                       const std::filesystem::path& log) {
  std::vector<std::string> argv{SEEDUMI_CLI, "--data", data.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return spawn(std::move(argv), log);
}

// A shell command line in the background, exec'd so that the pid is the command's own.
inline pid_t spawn_shell(const std::string& command, const std::filesystem::path& log) {
  return spawn({"/bin/sh", "-c", "exec " + command}, log);
}

// Waits until `log` contains `text`, reading it every `poll`; false when `timeout` passed first.
inline bool wait_for_log(const std::filesystem::path& log, const std::string& text,
                         std::chrono::seconds timeout, std::chrono::milliseconds poll) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (read_all(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(poll);
  }
  return false;
}

}  // namespace seedumi::cli_test
