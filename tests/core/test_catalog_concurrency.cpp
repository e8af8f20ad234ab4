// Catalog: the CLI and the studio may have one catalog open at once. WAL and
// the busy timeout must serialise their writes without SQLITE_BUSY escaping.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>
#include "tests/core/temp_dir.hpp"

#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

using seedumi::test::TempDir;

constexpr TimeNs kT0 = 1'797'051'012'123'000'000;
constexpr int kEpisodesPerWriter = 150;

// One writer's share of the work: each episode is several separate transactions,
// so two writers interleave at many points.
void write_episodes(const fs::path& file, const std::string& writer) {
  Catalog c(file);
  const std::string session = "ss-" + writer;
  c.create_session({session, kT0, std::nullopt, writer, "station-" + writer, ""});
  for (int i = 0; i < kEpisodesPerWriter; ++i) {
    EpisodeRecord e;
    e.uid = "ep-" + writer + "-" + std::to_string(i);
    e.session_uid = session;
    e.kind = EpisodeKind::HumanDemo;
    e.task = "table_cleaning";
    e.operator_name = writer;
    e.started_ns = kT0 + i * kNsPerSecond;
    c.begin_episode(e);
    c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + kNsPerSecond,
                     session + "/" + e.uid);
    c.set_success(e.uid, i % 2 == 0);
    // Reads interleave with the other writer's commits.
    if (c.get_episode(e.uid)->status != EpisodeStatus::Complete) {
      throw std::runtime_error("episode " + e.uid + " did not read back as complete");
    }
  }
  c.end_session(session, kT0 + kEpisodesPerWriter * kNsPerSecond);
}

void expect_all_rows(const fs::path& file, const std::set<std::string>& writers) {
  Catalog c(file);
  EXPECT_EQ(c.count_episodes(), writers.size() * kEpisodesPerWriter);
  EXPECT_EQ(c.sessions().size(), writers.size());
  // The schema was created once even though several openers raced to create it.
  EXPECT_EQ(c.tasks().size(), 5u);
  EXPECT_EQ(c.objects().size(), 5u);
  for (const auto& writer : writers) {
    EpisodeFilter filter;
    filter.session_uid = "ss-" + writer;
    const auto episodes = c.list_episodes(filter);
    ASSERT_EQ(episodes.size(), static_cast<std::size_t>(kEpisodesPerWriter)) << writer;
    for (const auto& e : episodes) {
      EXPECT_EQ(e.status, EpisodeStatus::Complete) << e.uid;
      EXPECT_TRUE(e.success.has_value()) << e.uid;
    }
    EXPECT_TRUE(c.get_session("ss-" + writer)->ended_ns) << writer;
  }
}

}  // namespace

TEST(CatalogConcurrency, TwoCatalogObjectsSeeEachOthersChanges) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  Catalog studio(file);
  Catalog cli(file);
  EpisodeRecord e;
  e.uid = "ep-1";
  e.kind = EpisodeKind::Rollout;
  e.task = "air_freshener_spray";
  e.started_ns = kT0;
  studio.begin_episode(e);
  ASSERT_TRUE(cli.get_episode("ep-1"));
  EXPECT_EQ(cli.get_episode("ep-1")->status, EpisodeStatus::Recording);
  studio.finish_episode("ep-1", EpisodeStatus::Complete, kT0 + kNsPerSecond, "s/ep-1");
  cli.set_notes("ep-1", "from the CLI");
  cli.discard("ep-1");
  const auto seen = studio.get_episode("ep-1");
  EXPECT_EQ(seen->notes, "from the CLI");
  EXPECT_EQ(seen->status, EpisodeStatus::Discarded);
  studio.restore("ep-1");
  EXPECT_EQ(cli.get_episode("ep-1")->status, EpisodeStatus::Complete);
}

TEST(CatalogConcurrency, ReadsProceedWhileAnotherProcessHoldsTheWriteLock) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  Catalog studio(file);
  Catalog impatient(file, CatalogOptions{.busy_timeout_ms = 0});
  for (const char* uid : {"ep-1", "ep-2"}) {
    EpisodeRecord e;
    e.uid = uid;
    e.kind = EpisodeKind::Babbling;
    e.started_ns = kT0;
    studio.begin_episode(e);
    studio.finish_episode(uid, EpisodeStatus::Complete, kT0 + 1, std::string("s/") + uid);
  }
  studio.discard("ep-1");
  std::string busy_message;
  std::size_t seen_during_delete = 0;
  studio.empty_bin([&](const EpisodeRecord&) {
    // empty_bin holds the write lock while files are deleted.
    seen_during_delete = impatient.list_episodes().size();
    EXPECT_EQ(impatient.get_episode("ep-1")->status, EpisodeStatus::Discarded);
    try {
      impatient.restore("ep-1");
    } catch (const IoError& error) {
      busy_message = error.what();
    }
  });
  EXPECT_EQ(seen_during_delete, 1u);
  EXPECT_NE(busy_message.find("busy"), std::string::npos) << busy_message;
  EXPECT_NE(busy_message.find(file.string()), std::string::npos) << busy_message;
  EXPECT_FALSE(impatient.get_episode("ep-1"));
  // With the lock released, the impatient connection writes again.
  impatient.set_notes("ep-2", "ok");
  EXPECT_EQ(studio.get_episode("ep-2")->notes, "ok");
}

TEST(CatalogConcurrency, TwoThreadsWithTheirOwnCatalogs) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  std::string errors[2];
  std::thread writers[2];
  for (int w = 0; w < 2; ++w) {
    writers[w] = std::thread([&, w] {
      try {
        write_episodes(file, "thread" + std::to_string(w));
      } catch (const std::exception& e) {
        errors[w] = e.what();
      }
    });
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(errors[0], "");
  EXPECT_EQ(errors[1], "");
  expect_all_rows(file, {"thread0", "thread1"});
}

TEST(CatalogConcurrency, ForkedChildProcessWritesConcurrently) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  // Both processes open the not yet existing file, so they also race to create it.
  std::fflush(nullptr);
  const pid_t child = fork();
  ASSERT_GE(child, 0) << "fork failed";
  if (child == 0) {
    int code = 0;
    try {
      write_episodes(file, "child");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child writer failed: %s\n", e.what());
      code = 1;
    }
    _exit(code);  // no gtest teardown or static destructors in the child
  }
  std::string parent_error;
  try {
    write_episodes(file, "parent");
  } catch (const std::exception& e) {
    parent_error = e.what();
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child did not exit normally";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "child writer failed (its message is on stderr)";
  EXPECT_EQ(parent_error, "");
  expect_all_rows(file, {"child", "parent"});
}
