#pragma once
// Running `seedumi` on a pseudo-terminal, as an operator's shell would: the pty's slave is its
// controlling terminal and stdin, so its keyboard handling (KeyboardEStop, the eval operator's
// keys) sees a real terminal; the test types on the master.
#include <pty.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace seedumi::cli_test {

// `seedumi --data DATA ARGS` with the pty's slave as its controlling terminal and stdin, stdout
// and stderr into `log`.
inline pid_t spawn_on_terminal(int slave, const std::filesystem::path& data,
                               std::vector<std::string> args, const std::filesystem::path& log) {
  std::vector<std::string> argv{SEEDUMI_CLI, "--data", data.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setsid();
    ::ioctl(slave, TIOCSCTTY, 0);
    ::dup2(slave, 0);
    std::FILE* out = std::fopen(log.c_str(), "w");
    ::dup2(::fileno(out), 1);
    ::dup2(::fileno(out), 2);
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace seedumi::cli_test
