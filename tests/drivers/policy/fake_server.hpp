#pragma once
// Starts tests/drivers/policy/fake_policy_server.py (Debian's python3 with
// python3-websockets and python3-msgpack) on a free port and stops it.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace seedumi::testing {

class FakePolicyServer {
 public:
  explicit FakePolicyServer(std::vector<std::string> args = {}) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<std::string> argv_s{
        "/usr/bin/python3",
        std::string(SEEDUMI_SOURCE_DIR) + "/tests/drivers/policy/fake_policy_server.py"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("cannot start the fake policy server");
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    FILE* f = fdopen(out[0], "r");
    char line[128] = {};
    if (!f || !fgets(line, sizeof line, f) || std::string(line).rfind("PORT ", 0) != 0)
      throw std::runtime_error("the fake policy server did not print its port");
    port_ = std::stoi(std::string(line).substr(5));
    fclose(f);
  }
  ~FakePolicyServer() { stop(); }
  FakePolicyServer(const FakePolicyServer&) = delete;
  FakePolicyServer& operator=(const FakePolicyServer&) = delete;

  std::string uri() const { return "ws://127.0.0.1:" + std::to_string(port_); }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);  // like a server that dies: no close frame
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace seedumi::testing
