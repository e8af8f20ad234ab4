// kill -9 of a recording `seedumi record` at many random instants: after
// recovery every episode opens, and the one in progress lost at most 250 ms of
// encoder and pose data and 1 s of video.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "core/episode/episode_reader.hpp"
#include "core/time/clock.hpp"
#include "core/video/video_reader.hpp"
#include "tests/app/support/cli_run.hpp"

extern char** environ;

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

cli_test::RunResult run_cli(const std::vector<std::string>& args) {
  std::string cmd = SEEDUMI_CLI;
  for (const auto& a : args) cmd += " '" + a + "'";
  return cli_test::run_shell(cmd + " 2>/dev/null");
}

// A recording child whose stderr we read line by line.
struct Child {
  pid_t pid = -1;
  FILE* err = nullptr;
};

Child spawn_recorder(const fs::path& data, double seconds, int episodes) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  const std::string data_s = data.string();
  const std::string secs = std::to_string(seconds);
  const std::string eps = std::to_string(episodes);
  std::vector<std::string> args = {SEEDUMI_CLI, "--data",     data_s, "record", "--seconds",
                                   secs,        "--episodes", eps,    "--task", "screw_driving"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child c;
  if (posix_spawn(&c.pid, SEEDUMI_CLI, &actions, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  c.err = ::fdopen(fds[0], "r");
  return c;
}

std::string read_line(FILE* f) {
  std::string line;
  int ch;
  while ((ch = std::fgetc(f)) != EOF && ch != '\n') line.push_back(char(ch));
  return line;
}

// The recorder's "started episode UID at monotonic_ns T" line: sets uid and started_ns.
bool parse_started(const std::string& line, std::string& uid, TimeNs& started_ns) {
  long long mono = 0;
  char buf[128] = {};
  if (std::sscanf(line.c_str(), "started episode %127s at monotonic_ns %lld", buf, &mono) != 2)
    return false;
  uid = buf;
  started_ns = mono;
  return true;
}

}  // namespace

TEST(CliCrashRecovery, KillNineAtRandomInstantsLosesAtMostTheBound) {
  const auto data = fs::temp_directory_path() / ("seedumi-kill9-" + std::to_string(::getpid()));
  fs::remove_all(data);
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> delay_ms(50, 2300);
  constexpr int kTrials = 10;
  constexpr double kEpisodeSeconds = 0.8;
  int checked = 0;

  for (int trial = 0; trial < kTrials; ++trial) {
    Child child = spawn_recorder(data, kEpisodeSeconds, 3);
    ASSERT_GT(child.pid, 0);
    // Wait for the first episode to start, then kill at a random instant
    // (inside an episode, during a stop, or between two episodes).
    std::string uid;
    TimeNs started_ns = 0;
    for (std::string line = read_line(child.err); !line.empty() || !std::feof(child.err);
         line = read_line(child.err)) {
      if (parse_started(line, uid, started_ns)) break;
    }
    ASSERT_FALSE(uid.empty()) << "the recorder never started an episode";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const TimeNs kill_ns = monotonic_now_ns();
    ::kill(child.pid, SIGKILL);
    int status = 0;
    ::waitpid(child.pid, &status, 0);
    // Every "started" line tells which episode was recording at the kill.
    for (std::string line = read_line(child.err); !line.empty() || !std::feof(child.err);
         line = read_line(child.err)) {
      parse_started(line, uid, started_ns);
    }
    std::fclose(child.err);

    const auto recovered = run_cli({"--data", data.string(), "--json", "recover"});
    ASSERT_EQ(recovered.exit_code, 0) << recovered.out;

    // Every episode in the catalog opens and verifies.
    const auto list = run_cli({"--data", data.string(), "--json", "list"});
    ASSERT_EQ(list.exit_code, 0);
    const auto episodes = nlohmann::json::parse(list.out)["episodes"];
    for (const auto& e : episodes) {
      const auto uid_e = e["uid"].get<std::string>();
      EXPECT_NE(e["status"], "recording") << uid_e;
      const auto inspect = run_cli({"--data", data.string(), "--json", "inspect", uid_e});
      EXPECT_EQ(inspect.exit_code, 0)
          << "trial " << trial << ": episode " << uid_e << " does not open";
    }

    // The episode in progress at the kill: loss within the bound.
    const auto row = std::find_if(episodes.begin(), episodes.end(),
                                  [&](const auto& e) { return e["uid"] == uid; });
    if (row == episodes.end()) {
      // Killed before the catalog row or any flush existed: it went to the bin.
      const auto bin =
          run_cli({"--data", data.string(), "--json", "list", "--status", "discarded"});
      EXPECT_NE(bin.out.find(uid), std::string::npos) << "episode " << uid << " vanished";
      continue;
    }
    const fs::path folder = data / (*row)["path"].get<std::string>();
    const auto reader = EpisodeReader::open(folder / "episode.h5");
    // Nothing is recorded after the episode's planned end (stop), so the
    // reference instant is the earlier of the kill and that end.
    const TimeNs reference_ns = std::min(kill_ns, started_ns + TimeNs(kEpisodeSeconds * 1e9));
    for (const char* stream : {"human_encoders", "robot_encoders", "robot_commands",
                               "robot_joint_state", "wrist_pose"}) {
      const auto& s = reader.stream(stream);
      // An episode killed in its first flush interval may hold no rows yet:
      // then everything since its start is what was lost.
      const TimeNs kept_until = s.rows > 0 ? s.last_t_host_ns : started_ns;
      const double lost_ms = double(reference_ns - kept_until) * 1e-6;
      EXPECT_LE(lost_ms, 250.0) << stream << " lost " << lost_ms << " ms in trial " << trial;
    }
    const auto& fisheye = reader.stream("fisheye");
    if (fisheye.rows > 0 && fs::exists(folder / "fisheye.mp4")) {
      TimeNs last_frame_ns = started_ns;
      try {
        const auto probe = VideoReader::probe(folder / "fisheye.mp4");
        if (probe.frame_count > 0)
          last_frame_ns = fisheye.first_t_host_ns + probe.last_pts_us * 1000;
      } catch (const std::exception&) {
        // killed before the first fragment was complete
      }
      const double lost_ms = double(reference_ns - last_frame_ns) * 1e-6;
      EXPECT_LE(lost_ms, 1000.0) << "video lost " << lost_ms << " ms in trial " << trial;
    }
    ++checked;
  }
  EXPECT_GE(checked, kTrials / 2) << "too few trials reached an episode with data";
  fs::remove_all(data);
}
