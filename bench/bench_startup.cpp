// Start-up time of seedumi-studio: from exec() to the first exposed, painted
// window with the event loop running, timed from outside (fork + exec + a
// pipe on the child's stderr), plus the studio's own phase marks
// (SEEDUMI_STUDIO_STARTUP_PROBE). Needs a display: run under xvfb-run.
//
//   xvfb-run -a -s "-screen 0 1280x800x24" build-studio/bench/bench_startup
//       --studio build-studio/app/studio/seedumi-studio --runs 5
//
// Prints one JSON object: per rig, exec->interactive median/min/max ms and
// the phase marks of the median run.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr const char* kProbeLine = "startup-probe: ";

struct RunResult {
  double exec_to_interactive_ms = 0.0;
  std::string phases_json;  // the studio's own marks as a JSON object, ms since run_studio()
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// One launch in a fresh data root; the studio quits by itself (--quit-after).
RunResult launch_once(const std::string& studio, const std::string& rig, int run_index) {
  const auto data = std::filesystem::temp_directory_path() /
                    ("seedumi-bench-startup-" + std::to_string(::getpid()) + "-" + rig + "-" +
                     std::to_string(run_index));
  std::filesystem::remove_all(data);
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw std::runtime_error("pipe() failed");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    ::dup2(pipe_fd[1], STDERR_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, STDOUT_FILENO);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    ::setenv("SEEDUMI_STUDIO_STARTUP_PROBE", "1", 1);
    const std::string data_arg = data.string();
    ::execl(studio.c_str(), studio.c_str(), "--rig", rig.c_str(), "--data", data_arg.c_str(),
            "--countdown", "0", "--quit-after", "1.5", static_cast<char*>(nullptr));
    std::perror("exec seedumi-studio");
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  RunResult result;
  std::string buffer;
  bool seen = false;
  char chunk[4096];
  for (;;) {
    pollfd pfd{pipe_fd[0], POLLIN, 0};
    if (::poll(&pfd, 1, 60'000) <= 0) {
      ::kill(pid, SIGKILL);
      throw std::runtime_error("no start-up probe line from the studio within 60 s (rig " + rig +
                               ")");
    }
    const ssize_t n = ::read(pipe_fd[0], chunk, sizeof chunk);
    if (n <= 0) break;  // the child closed stderr: it exited
    buffer.append(chunk, static_cast<std::size_t>(n));
    const auto at = buffer.find(kProbeLine);
    if (!seen && at != std::string::npos && buffer.find('\n', at) != std::string::npos) {
      result.exec_to_interactive_ms = ms_since(t0);
      const auto begin = at + std::strlen(kProbeLine);
      result.phases_json = buffer.substr(begin, buffer.find('\n', at) - begin);
      seen = true;
    }
  }
  ::close(pipe_fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::filesystem::remove_all(data);
  if (!seen) {
    throw std::runtime_error("the studio (rig " + rig + ") exited without a probe line; stderr:\n" +
                             buffer);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("the studio (rig " + rig + ") exited with status " +
                             std::to_string(status) + "; stderr:\n" + buffer);
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  std::string studio;
  int runs = 5;
  std::vector<std::string> rigs = {"sim", "synthetic"};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--studio" && i + 1 < argc) {
      studio = argv[++i];
    } else if (arg == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--rig" && i + 1 < argc) {
      rigs = {argv[++i]};
    } else {
      std::cerr << "usage: bench_startup --studio PATH [--runs N] [--rig sim|synthetic]\n";
      return 2;
    }
  }
  if (studio.empty() || !std::filesystem::exists(studio)) {
    std::cerr << "bench_startup: --studio must name the seedumi-studio executable\n";
    return 2;
  }
  if (std::getenv("DISPLAY") == nullptr) {
    std::cerr
        << "bench_startup: no DISPLAY; run it under xvfb-run -a -s \"-screen 0 1280x800x24\"\n";
    return 2;
  }
  try {
    std::cout << "{\"bench\": \"studio_startup\", \"runs\": " << runs << ", \"rigs\": {";
    for (std::size_t r = 0; r < rigs.size(); ++r) {
      std::vector<RunResult> results;
      for (int i = 0; i < runs; ++i) {
        results.push_back(launch_once(studio, rigs[r], i));
        std::cerr << rigs[r] << " run " << i + 1 << "/" << runs << ": "
                  << results.back().exec_to_interactive_ms << " ms\n";
      }
      std::sort(results.begin(), results.end(), [](const RunResult& a, const RunResult& b) {
        return a.exec_to_interactive_ms < b.exec_to_interactive_ms;
      });
      const RunResult& median = results[results.size() / 2];
      std::cout << (r ? ", " : "") << "\"" << rigs[r] << "\": {\"exec_to_interactive_ms\": {"
                << "\"median\": " << median.exec_to_interactive_ms
                << ", \"min\": " << results.front().exec_to_interactive_ms
                << ", \"max\": " << results.back().exec_to_interactive_ms
                << "}, \"median_run_phases_ms\": " << median.phases_json << "}";
    }
    std::cout << "}}" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bench_startup: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
