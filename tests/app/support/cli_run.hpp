#pragma once
// Running the real `seedumi` executable from an end-to-end test: one process per command, its
// stdout captured, its stderr through a file, in a data folder of the test's own.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace seedumi::cli_test {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` through the shell; stderr lands in `stderr_file` and comes back in err.
inline RunResult run(const std::string& command, const std::filesystem::path& stderr_file) {
  RunResult r;
  FILE* p = ::popen((command + " 2>'" + stderr_file.string() + "'").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_all(stderr_file);
  return r;
}

// `seedumi --data DATA ARGS`.
inline RunResult run_cli(const std::filesystem::path& data, const std::string& args) {
  return run(std::string(SEEDUMI_CLI) + " --data '" + data.string() + "' " + args,
             data.string() + ".stderr");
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

}  // namespace seedumi::cli_test
