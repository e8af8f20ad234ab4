// `seedumi teleop` end to end on the simulated rig: a mapping made by `calibrate all --scale
// tiny --save`, then teleoperation through it with --record; the episode it leaves names the
// mapping, in the catalog and in the episode file's header.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/storage/episode_store.hpp"

namespace fs = std::filesystem;
using namespace seedumi;

namespace {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-teleop-" + std::to_string(::getpid()));
  return dir;
}

RunResult run_cli(const std::string& args) {
  const fs::path err = data_dir().string() + ".stderr";
  RunResult r;
  const std::string command = std::string(SEEDUMI_CLI) + " " + args + " 2>'" + err.string() + "'";
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

class CliTeleop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const RunResult r = run_cli("--data '" + data_dir().string() +
                                "' --json calibrate all --rig sim --scale tiny --save");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    uid_ = nlohmann::json::parse(r.out)["saved"]["uid"];
  }
  static void TearDownTestSuite() {
    fs::remove_all(data_dir());
    fs::remove(data_dir().string() + ".stderr");
  }
  static inline std::string uid_;
};

TEST_F(CliTeleop, RecordsATeleoperationEpisodeThatNamesTheMapping) {
  ASSERT_FALSE(uid_.empty());
  const RunResult r = run_cli("--json teleop --mapping " + uid_ + " --duration-s 2 --catalog '" +
                              data_dir().string() + "' --record --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mapping_uid"], uid_);
  EXPECT_EQ(j["mapping"], "learned");
  EXPECT_EQ(j["state"], "finished");
  EXPECT_EQ(j["stream_losses"], 0);  // 1 s of watchdog: only a dead stream trips it
  EXPECT_GT(j["latency"]["sample_to_command"]["count"].get<int>(), 1000);
  EXPECT_GT(j["latency"]["sample_to_command"]["p99_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["configured_latency"]["hand_transport_delay_ms"], 2.0);
  EXPECT_EQ(j["guard"]["faults"], 0);
  const std::string episode = j["episode"]["uid"];
  EXPECT_EQ(j["episode"]["status"], "complete");

  Catalog catalog(data_dir() / "catalog.sqlite");
  const auto e = catalog.get_episode(episode);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EpisodeKind::Teleoperation);
  EXPECT_EQ(e->mapping_uid, uid_);
  const EpisodeReader reader = EpisodeReader::open(data_dir() / e->relative_path / kEpisodeFile);
  EXPECT_EQ(reader.header().header.mapping_uid, uid_);
  for (const char* stream :
       {"robot_encoders", "robot_commands", "robot_joint_state", "human_encoders", "wrist_pose"}) {
    ASSERT_TRUE(reader.has_stream(stream)) << stream;
    EXPECT_GT(reader.stream(stream).rows, 100u) << stream;
  }
}

TEST_F(CliTeleop, AnUnknownMappingMovesNothing) {
  const RunResult r = run_cli("teleop --mapping no-such-mapping --duration-s 1 --catalog '" +
                              data_dir().string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such-mapping"), std::string::npos) << r.err;
}

}  // namespace
