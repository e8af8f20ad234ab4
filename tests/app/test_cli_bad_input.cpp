// Bad input through the real CLI: a full disk, an unwritable data folder, a
// missing codec, a corrupt episode and a corrupt catalog each give a clear
// error naming what is wrong, and nothing already recorded is lost.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/support/cli_run.hpp"

using namespace std::string_literals;
namespace fs = std::filesystem;
using seedumi::cli_test::run_shell;
using seedumi::cli_test::RunResult;

namespace {

// stdout and stderr together.
RunResult sh(const std::string& command) {
  return run_shell(command + " 2>&1");
}

std::string cli(const fs::path& data) {
  return std::string(SEEDUMI_CLI) + " --data '" + data.string() + "'";
}

struct CliBadInput : ::testing::Test {
  fs::path data =
      fs::temp_directory_path() / ("seedumi-bad-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::remove_all(data); }
  void TearDown() override { fs::remove_all(data); }
  nlohmann::json list(const std::string& extra = "") {
    const auto r = sh(cli(data) + " --json list " + extra + " 2>/dev/null");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return nlohmann::json::parse(r.out)["episodes"];
  }
};

}  // namespace

TEST_F(CliBadInput, FullDiskStopsRecordingCleanlyAndKeepsWhatWasFlushed) {
  // A good episode first: it must survive untouched.
  ASSERT_EQ(sh(cli(data) + " record --seconds 1 --no-video").exit_code, 0);
  // Then a "disk" that fills up: no file may grow beyond 2 MB (ulimit -f is in
  // 1 KiB blocks; SIGXFSZ ignored so writes fail with EFBIG instead of killing us).
  const auto r = sh("bash -c \"trap '' XFSZ; ulimit -f 2048; exec " + cli(data) +
                    " record --seconds 20 --no-video\"");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("episode.h5"), std::string::npos) << "the message names the file:\n"
                                                         << r.out;

  // With space back, the next start recovers the episode; both open.
  const auto recovered = sh(cli(data) + " recover");
  EXPECT_EQ(recovered.exit_code, 0) << recovered.out;
  const auto episodes = list();
  ASSERT_EQ(episodes.size(), 2u);
  int complete = 0, partial = 0;
  for (const auto& e : episodes) {
    const auto inspect =
        sh(cli(data) + " --json inspect " + e["uid"].get<std::string>() + " 2>/dev/null");
    ASSERT_EQ(inspect.exit_code, 0) << inspect.out;
    const auto j = nlohmann::json::parse(inspect.out);
    std::size_t samples = 0;
    for (const auto& s : j["streams"]) {
      if (s["stream"] == "human_encoders") samples = s["samples"].get<std::size_t>();
    }
    EXPECT_GT(samples, 500u) << "flushed rows were lost in " << e["uid"];
    if (e["status"] == "complete") ++complete;
    if (e["status"] == "recovered") ++partial;
  }
  EXPECT_EQ(complete, 1);
  EXPECT_EQ(partial, 1);
  EXPECT_TRUE(fs::is_empty(data / "staging"));
}

TEST_F(CliBadInput, UnwritableDataFolderNamesTheFolder) {
  fs::create_directories(data);
  std::ofstream(data / "a-file") << "not a folder";
  const auto r = sh(cli(data / "a-file" / "data") + " record --seconds 1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find((data / "a-file").string()), std::string::npos) << r.out;
}

TEST_F(CliBadInput, MissingCodecIsNamedAndLeavesNoEpisode) {
  const auto r = sh(cli(data) + " record --seconds 1 --codec no_such_codec");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("no_such_codec"), std::string::npos) << r.out;
  EXPECT_TRUE(list("--include-discarded").empty());
  EXPECT_TRUE(fs::is_empty(data / "staging"));
}

TEST_F(CliBadInput, CorruptEpisodeAndCatalogGiveCleanErrors) {
  ASSERT_EQ(sh(cli(data) + " record --seconds 1").exit_code, 0);
  const auto episodes = list();
  ASSERT_EQ(episodes.size(), 1u);
  const auto uid = episodes[0]["uid"].get<std::string>();
  const fs::path h5 = data / episodes[0]["path"].get<std::string>() / "episode.h5";

  // Flip one byte in the middle of the episode file.
  {
    std::fstream f(h5, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(fs::file_size(h5) / 2));
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x10);
    f.seekp(static_cast<std::streamoff>(fs::file_size(h5) / 2));
    f.write(&c, 1);
  }
  auto r = sh(cli(data) + " inspect " + uid);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(h5.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("corrupt"), std::string::npos) << r.out;

  // Truncate it.
  fs::resize_file(h5, fs::file_size(h5) / 3);
  r = sh(cli(data) + " inspect " + uid);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;

  // Garbage over the catalog header: every command refuses, naming the file,
  // and the file is left as it was for the user to rescue.
  const fs::path catalog = data / "catalog.sqlite";
  {
    std::fstream f(catalog, std::ios::in | std::ios::out | std::ios::binary);
    f.write("this is not sqlite", 18);
  }
  const auto before = fs::file_size(catalog);
  r = sh(cli(data) + " list");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(catalog.string()), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(catalog), before);
}
