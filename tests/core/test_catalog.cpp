// Catalog: creation and seeds, the episode lifecycle and the bin, queries, links.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <stdlib.h>
#include "tests/core/temp_dir.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

using seedumi::test::TempDir;

constexpr TimeNs kT0 = 1'797'051'012'123'000'000;  // 2026-12-12T04:50:12.123Z

EpisodeRecord episode(const std::string& uid, EpisodeKind kind, const std::string& task,
                      TimeNs started_ns) {
  EpisodeRecord e;
  e.uid = uid;
  e.kind = kind;
  e.task = task;
  e.started_ns = started_ns;
  e.operator_name = "alice";
  return e;
}

// Begins and finishes an episode lasting duration_s seconds.
void add_complete(Catalog& c, EpisodeRecord e, TimeNs duration_s) {
  c.begin_episode(e);
  c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + duration_s * kNsPerSecond,
                   "sessions/s1/" + e.uid);
}

std::vector<std::string> uids(const std::vector<EpisodeRecord>& episodes) {
  std::vector<std::string> out;
  for (const auto& e : episodes) out.push_back(e.uid);
  return out;
}

std::string raw_pragma(const fs::path& file, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* stmt = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

// Builds a filter; designated initializers would warn about the fields left out.
template <typename Fn>
EpisodeFilter F(Fn&& set) {
  EpisodeFilter f;
  set(f);
  return f;
}

template <typename Fn>
std::string config_error_message(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected ConfigError";
  return {};
}

}  // namespace

TEST(Catalog, FreshCatalogUsesWalVersionOneAndSeedsOnce) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  for (int open = 0; open < 3; ++open) {
    Catalog c(file);
    EXPECT_EQ(c.journal_mode(), "wal");
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    const auto tasks = c.tasks();
    ASSERT_EQ(tasks.size(), 5u);
    EXPECT_EQ(tasks[0].name, "screw_driving");
    EXPECT_EQ(tasks[1].title, "AirPods Case Insertion");
    EXPECT_EQ(tasks[2].name, "ball_throwing");
    EXPECT_EQ(tasks[3].title, "Table Cleaning");
    EXPECT_EQ(tasks[4].name, "air_freshener_spray");
    EXPECT_NE(tasks[0].description.find("screwdriver"), std::string::npos);
    const auto objects = c.objects();
    ASSERT_EQ(objects.size(), 5u);
    std::set<std::string> names;
    for (const auto& o : objects) names.insert(o.name);
    EXPECT_EQ(names, (std::set<std::string>{"rigid_block", "marker_pen", "rubber_ball",
                                            "foam_cylinder", "sponge_block"}));
    EXPECT_EQ(objects[3].stiffness, "soft");
    EXPECT_EQ(objects[4].grasp_type, "lateral/palmar");
    EXPECT_TRUE(c.operators().empty());
  }
  // The file itself says so, read by an independent connection.
  EXPECT_EQ(raw_pragma(file, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw_pragma(file, "PRAGMA user_version"), std::to_string(kCatalogSchemaVersion));
  EXPECT_EQ(raw_pragma(file, "SELECT count(*) FROM tasks"), "5");
  EXPECT_EQ(raw_pragma(file, "SELECT count(*) FROM objects"), "5");
}

TEST(Catalog, UidsAreSortableAndFilesystemSafe) {
  EXPECT_EQ(make_episode_uid(kT0, 0x1a2b), "ep-20261212T045012-123-00001a2b");
  EXPECT_EQ(make_session_uid(kT0, 0xffffffffu), "ss-20261212T045012-123-ffffffff");
  EXPECT_LT(make_episode_uid(kT0, 0xffffffffu), make_episode_uid(kT0 + kNsPerMs, 0));
  EXPECT_LT(make_episode_uid(kT0 + 999 * kNsPerMs, 7), make_episode_uid(kT0 + kNsPerSecond, 0));
  EXPECT_THROW(make_episode_uid(-1, 0), ConfigError);
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  EXPECT_NO_THROW(
      c.begin_episode(episode(make_episode_uid(kT0, 42), EpisodeKind::Babbling, "", kT0)));
}

TEST(Catalog, EpisodeLifecycleLabelsTrimsAndTheBin) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  SessionRecord session{"ss-1", kT0, std::nullopt, "alice", "station-a", ""};
  c.create_session(session);

  auto e = episode("ep-1", EpisodeKind::HumanDemo, "screw_driving", kT0);
  e.session_uid = "ss-1";
  e.object = "rigid_block";
  const auto id = c.begin_episode(e);
  EXPECT_GT(id, 0);
  auto got = c.get_episode("ep-1");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->id, id);
  EXPECT_EQ(got->status, EpisodeStatus::Recording);
  EXPECT_FALSE(got->ended_ns);
  EXPECT_EQ(got->session_uid, "ss-1");
  EXPECT_EQ(c.operators(), std::vector<std::string>{"alice"});

  c.finish_episode("ep-1", EpisodeStatus::Complete, kT0 + 12 * kNsPerSecond, "ss-1/ep-1");
  got = c.get_episode("ep-1");
  EXPECT_EQ(got->status, EpisodeStatus::Complete);
  EXPECT_EQ(got->ended_ns, kT0 + 12 * kNsPerSecond);
  EXPECT_EQ(got->relative_path, "ss-1/ep-1");
  EXPECT_FALSE(got->success);
  // Finishing twice is a caller bug, not a silent overwrite.
  EXPECT_THROW(c.finish_episode("ep-1", EpisodeStatus::Complete, kT0, "ss-1/ep-1"), ConfigError);

  c.set_success("ep-1", true);
  EXPECT_EQ(c.get_episode("ep-1")->success, true);
  c.set_success("ep-1", false);
  EXPECT_EQ(c.get_episode("ep-1")->success, false);
  c.set_success("ep-1", std::nullopt);
  EXPECT_FALSE(c.get_episode("ep-1")->success);
  c.set_success("ep-1", true);

  c.set_notes("ep-1", "bit slipped once");
  EXPECT_EQ(c.get_episode("ep-1")->notes, "bit slipped once");

  c.set_trim("ep-1", kNsPerSecond, 10 * kNsPerSecond);
  got = c.get_episode("ep-1");
  EXPECT_EQ(got->trim_in_ns, kNsPerSecond);
  EXPECT_EQ(got->trim_out_ns, 10 * kNsPerSecond);
  c.set_trim("ep-1", std::nullopt, 5 * kNsPerSecond);
  EXPECT_FALSE(c.get_episode("ep-1")->trim_in_ns);
  EXPECT_THROW(c.set_trim("ep-1", 5 * kNsPerSecond, 5 * kNsPerSecond), ConfigError);
  EXPECT_THROW(c.set_trim("ep-1", 6 * kNsPerSecond, 5 * kNsPerSecond), ConfigError);
  EXPECT_THROW(c.set_trim("ep-1", -1, std::nullopt), ConfigError);
  EXPECT_THROW(c.set_trim("ep-1", std::nullopt, -5), ConfigError);
  // A rejected trim leaves the previous one.
  EXPECT_EQ(c.get_episode("ep-1")->trim_out_ns, 5 * kNsPerSecond);
  c.set_trim("ep-1", std::nullopt, std::nullopt);
  EXPECT_FALSE(c.get_episode("ep-1")->trim_out_ns);

  c.discard("ep-1");
  got = c.get_episode("ep-1");
  EXPECT_EQ(got->status, EpisodeStatus::Discarded);
  EXPECT_EQ(got->status_before_discard, EpisodeStatus::Complete);
  EXPECT_EQ(got->relative_path, "ss-1/ep-1");
  EXPECT_TRUE(c.list_episodes().empty());
  EXPECT_EQ(uids(c.bin_contents()), std::vector<std::string>{"ep-1"});
  c.discard("ep-1");  // already in the bin: no change
  c.restore("ep-1");
  got = c.get_episode("ep-1");
  EXPECT_EQ(got->status, EpisodeStatus::Complete);
  EXPECT_FALSE(got->status_before_discard);
  EXPECT_EQ(got->success, true);  // labels survive the bin
  EXPECT_TRUE(c.bin_contents().empty());
  c.discard("ep-1");

  std::vector<std::string> deleted;
  const auto removed =
      c.empty_bin([&](const EpisodeRecord& r) { deleted.push_back(r.relative_path); });
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(deleted, std::vector<std::string>{"ss-1/ep-1"});
  EXPECT_FALSE(c.get_episode("ep-1"));
  EXPECT_TRUE(c.bin_contents().empty());
  // The session stays; only the episode went.
  EXPECT_TRUE(c.get_session("ss-1"));
}

TEST(Catalog, RestorePutsBackRecoveredAndRecordingCannotBeBinned) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.begin_episode(episode("ep-a", EpisodeKind::HumanDemo, "table_cleaning", kT0));
  c.begin_episode(episode("ep-b", EpisodeKind::HumanDemo, "table_cleaning", kT0 + 1));
  c.finish_episode("ep-a", EpisodeStatus::Complete, kT0 + kNsPerSecond, "s/ep-a");
  EXPECT_THROW(c.discard("ep-b"), ConfigError);
  EXPECT_THROW(c.restore("ep-b"), ConfigError);

  // What crash recovery sees at the next start.
  EXPECT_EQ(uids(c.episodes_in_status(EpisodeStatus::Recording)), std::vector<std::string>{"ep-b"});
  c.mark_recovered("ep-b", kT0 + 3 * kNsPerSecond, "s/ep-b");
  EXPECT_TRUE(c.episodes_in_status(EpisodeStatus::Recording).empty());
  EXPECT_EQ(c.get_episode("ep-b")->status, EpisodeStatus::Recovered);

  c.discard("ep-b");
  c.restore("ep-b");
  EXPECT_EQ(c.get_episode("ep-b")->status, EpisodeStatus::Recovered);
  c.restore("ep-b");  // not in the bin: no change
  EXPECT_EQ(c.get_episode("ep-b")->status, EpisodeStatus::Recovered);
}

TEST(Catalog, AnEpisodeWithoutFilesHasAnEmptyPath) {
  // Crash recovery finds a row whose folder never reached the disk.
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.begin_episode(episode("ep-lost", EpisodeKind::HumanDemo, "", kT0));
  c.finish_episode("ep-lost", EpisodeStatus::Recovered, kT0, "");
  EXPECT_EQ(c.get_episode("ep-lost")->relative_path, "");
  c.discard("ep-lost");
  std::vector<std::string> paths;
  EXPECT_EQ(c.empty_bin([&](const EpisodeRecord& r) { paths.push_back(r.relative_path); }), 1u);
  EXPECT_EQ(paths, std::vector<std::string>{""});
}

TEST(Catalog, EmptyBinStopsAtAFailingDeleteAndKeepsTheRest) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  for (int i = 1; i <= 4; ++i) {
    const std::string uid = "ep-" + std::to_string(i);
    add_complete(c, episode(uid, EpisodeKind::HumanDemo, "ball_throwing", kT0 + i), 5);
    c.discard(uid);
  }
  std::vector<std::string> deleted;
  EXPECT_THROW(c.empty_bin([&](const EpisodeRecord& r) {
    if (r.uid == "ep-2") throw IoError("cannot delete " + r.relative_path);
    deleted.push_back(r.uid);
  }),
               IoError);
  EXPECT_EQ(deleted, std::vector<std::string>{"ep-1"});
  EXPECT_FALSE(c.get_episode("ep-1"));
  for (const char* uid : {"ep-2", "ep-3", "ep-4"}) {
    const auto left = c.get_episode(uid);
    ASSERT_TRUE(left) << uid;
    EXPECT_EQ(left->status, EpisodeStatus::Discarded) << uid;
  }
  EXPECT_EQ(uids(c.bin_contents()), (std::vector<std::string>{"ep-2", "ep-3", "ep-4"}));
  // A later attempt picks up where the failed one stopped.
  EXPECT_EQ(c.empty_bin([&](const EpisodeRecord& r) { deleted.push_back(r.uid); }), 3u);
  EXPECT_EQ(deleted, (std::vector<std::string>{"ep-1", "ep-2", "ep-3", "ep-4"}));
  EXPECT_EQ(c.count_episodes(F([](EpisodeFilter& f) { f.discarded = DiscardedEpisodes::Include; })),
            0u);
}

TEST(Catalog, UnknownNamesAndUidsAreConfigErrors) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  auto msg = config_error_message(
      [&] { c.begin_episode(episode("ep-x", EpisodeKind::HumanDemo, "juggling", kT0)); });
  EXPECT_NE(msg.find("juggling"), std::string::npos) << msg;
  EXPECT_NE(msg.find("screw_driving, airpods_insertion"), std::string::npos) << msg;

  auto bad_object = episode("ep-x", EpisodeKind::HumanDemo, "screw_driving", kT0);
  bad_object.object = "anvil";
  msg = config_error_message([&] { c.begin_episode(bad_object); });
  EXPECT_NE(msg.find("anvil"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sponge_block"), std::string::npos) << msg;

  auto bad_session = episode("ep-x", EpisodeKind::HumanDemo, "", kT0);
  bad_session.session_uid = "ss-nope";
  msg = config_error_message([&] { c.begin_episode(bad_session); });
  EXPECT_NE(msg.find("ss-nope"), std::string::npos) << msg;
  // None of the refused episodes reached the catalog.
  EXPECT_EQ(c.count_episodes(), 0u);

  for (const char* uid : {"", "../escape", "a/b", ".hidden", "sp ace"}) {
    EXPECT_THROW(c.begin_episode(episode(uid, EpisodeKind::Babbling, "", kT0)), ConfigError) << uid;
  }
  c.begin_episode(episode("ep-ok", EpisodeKind::Babbling, "", kT0));
  EXPECT_THROW(c.begin_episode(episode("ep-ok", EpisodeKind::Babbling, "", kT0)), ConfigError);
  for (const char* path : {"/abs/ep-ok", "../ep-ok", "a/../../ep-ok", ".", "a/.."}) {
    EXPECT_THROW(c.finish_episode("ep-ok", EpisodeStatus::Complete, kT0, path), ConfigError)
        << path;
  }
  EXPECT_THROW(c.finish_episode("ep-ok", EpisodeStatus::Discarded, kT0, "s/ep-ok"), ConfigError);
  EXPECT_THROW(c.finish_episode("ep-ok", EpisodeStatus::Complete, kT0 - 1, "s/ep-ok"), ConfigError);

  msg = config_error_message([&] { c.set_notes("ep-missing", "x"); });
  EXPECT_NE(msg.find("ep-missing"), std::string::npos) << msg;
  EXPECT_THROW(c.set_success("ep-missing", true), ConfigError);
  EXPECT_THROW(c.set_trim("ep-missing", 0, 1), ConfigError);
  EXPECT_THROW(c.discard("ep-missing"), ConfigError);
  EXPECT_THROW(c.restore("ep-missing"), ConfigError);
  EXPECT_THROW(c.replays_of("ep-missing"), ConfigError);
  EXPECT_THROW(c.source_of("ep-missing"), ConfigError);
  EXPECT_THROW(c.end_session("ss-missing", kT0), ConfigError);
  EXPECT_FALSE(c.get_episode("ep-missing"));
}

TEST(Catalog, SessionsTasksObjectsAndOperatorsCanBeAdded) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.create_session({"ss-2", kT0 + 10, std::nullopt, "bob", "rig-b", "afternoon"});
  c.create_session({"ss-1", kT0, std::nullopt, "", "rig-a", ""});
  EXPECT_THROW(c.create_session({"ss-1", kT0, std::nullopt, "", "", ""}), ConfigError);
  EXPECT_THROW(c.end_session("ss-1", kT0 - 1), ConfigError);
  c.end_session("ss-1", kT0 + kNsPerSecond);
  const auto sessions = c.sessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].uid, "ss-1");
  EXPECT_EQ(sessions[0].ended_ns, kT0 + kNsPerSecond);
  EXPECT_EQ(sessions[1].operator_name, "bob");
  EXPECT_EQ(sessions[1].station, "rig-b");
  EXPECT_FALSE(sessions[1].ended_ns);

  c.add_task({"cup_stacking", "Cup Stacking", "stack three cups"});
  EXPECT_THROW(c.add_task({"cup_stacking", "", ""}), ConfigError);
  EXPECT_THROW(c.add_task({"Cup Stacking", "", ""}), ConfigError);
  EXPECT_EQ(c.tasks().back().name, "cup_stacking");
  c.add_object({"tennis_ball", "", "67 mm", "sphere", "medium", "spherical", ""});
  EXPECT_EQ(c.objects().back().title, "tennis_ball");
  auto e = episode("ep-1", EpisodeKind::HumanDemo, "cup_stacking", kT0);
  e.object = "tennis_ball";
  e.operator_name = "carol";
  EXPECT_NO_THROW(c.begin_episode(e));
  c.add_operator("dave");
  c.add_operator("dave");
  EXPECT_EQ(c.operators(), (std::vector<std::string>{"bob", "carol", "dave"}));
  EXPECT_THROW(c.add_operator(""), ConfigError);
}

TEST(Catalog, FiltersSortingAndTextSearch) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  auto a = episode("ep-a", EpisodeKind::HumanDemo, "screw_driving", kT0 + 1 * kNsPerSecond);
  a.notes = "Great run, 100% clean";
  add_complete(c, a, 30);
  auto b = episode("ep-b", EpisodeKind::HumanDemo, "airpods_insertion", kT0 + 2 * kNsPerSecond);
  b.operator_name = "Bob";
  add_complete(c, b, 10);
  auto r = episode("ep-r", EpisodeKind::RobotReplay, "", kT0 + 3 * kNsPerSecond);
  r.object = "rubber_ball";
  add_complete(c, r, 20);
  auto t = episode("ep-t", EpisodeKind::Teleoperation, "screw_driving", kT0 + 4 * kNsPerSecond);
  add_complete(c, t, 40);
  auto d = episode("ep-d", EpisodeKind::HumanDemo, "screw_driving", kT0 + 5 * kNsPerSecond);
  add_complete(c, d, 5);
  c.discard("ep-d");
  c.begin_episode(
      episode("ep-live", EpisodeKind::Rollout, "ball_throwing", kT0 + 6 * kNsPerSecond));
  c.set_success("ep-a", true);
  c.set_success("ep-t", false);

  using V = std::vector<std::string>;
  const auto list = [&](auto&& set) { return uids(c.list_episodes(F(set))); };
  EXPECT_EQ(uids(c.list_episodes()), (V{"ep-a", "ep-b", "ep-r", "ep-t", "ep-live"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.discarded = DiscardedEpisodes::Include; }),
            (V{"ep-a", "ep-b", "ep-r", "ep-t", "ep-d", "ep-live"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.kind = EpisodeKind::HumanDemo; }), (V{"ep-a", "ep-b"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.status = EpisodeStatus::Discarded; }), (V{"ep-d"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.status = EpisodeStatus::Recording; }), (V{"ep-live"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.task = "screw_driving"; }), (V{"ep-a", "ep-t"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.object = "rubber_ball"; }), (V{"ep-r"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.success = SuccessFilter::Success; }), (V{"ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.success = SuccessFilter::Failure; }), (V{"ep-t"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.success = SuccessFilter::Unlabelled; }),
            (V{"ep-b", "ep-r", "ep-live"}));
  EXPECT_EQ(list([](EpisodeFilter& f) {
              f.since_ns = kT0 + 2 * kNsPerSecond;
              f.until_ns = kT0 + 4 * kNsPerSecond;
            }),
            (V{"ep-b", "ep-r"}));
  EXPECT_EQ(list([](EpisodeFilter& f) {
              f.kind = EpisodeKind::HumanDemo;
              f.task = "screw_driving";
              f.discarded = DiscardedEpisodes::Include;
            }),
            (V{"ep-a", "ep-d"}));

  // Text search: any of task, object, operator, notes; case-insensitive; wildcards literal.
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "AIRPODS"; }), (V{"ep-b"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "bob"; }), (V{"ep-b"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "rubber"; }), (V{"ep-r"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "great run"; }), (V{"ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "100%"; }), (V{"ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "%"; }), (V{"ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "screw_"; }), (V{"ep-a", "ep-t"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.text = "nothing like this"; }), V{});
  EXPECT_EQ(list([](EpisodeFilter& f) {
              f.success = SuccessFilter::Failure;
              f.text = "screw";
            }),
            (V{"ep-t"}));

  // Sorting; episodes still recording have no duration and sort first ascending.
  EXPECT_EQ(list([](EpisodeFilter& f) { f.sort_direction = SortDirection::Descending; }),
            (V{"ep-live", "ep-t", "ep-r", "ep-b", "ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.sort_key = EpisodeSortKey::Duration; }),
            (V{"ep-live", "ep-b", "ep-r", "ep-a", "ep-t"}));
  EXPECT_EQ(list([](EpisodeFilter& f) {
              f.sort_key = EpisodeSortKey::Duration;
              f.sort_direction = SortDirection::Descending;
              f.limit = 2;
            }),
            (V{"ep-t", "ep-a"}));
  EXPECT_EQ(list([](EpisodeFilter& f) { f.sort_key = EpisodeSortKey::Task; }),
            (V{"ep-r", "ep-b", "ep-live", "ep-a", "ep-t"}));
  EXPECT_EQ(list([](EpisodeFilter& f) {
              f.sort_key = EpisodeSortKey::Operator;
              f.sort_direction = SortDirection::Descending;
            }),
            (V{"ep-b", "ep-live", "ep-t", "ep-r", "ep-a"}));

  EXPECT_EQ(c.count_episodes(), 5u);
  EXPECT_EQ(c.count_episodes(F([](EpisodeFilter& f) {
    f.task = "screw_driving";
    f.discarded = DiscardedEpisodes::Include;
  })),
            3u);
  EXPECT_EQ(c.count_episodes(F([](EpisodeFilter& f) { f.text = "bob"; })), 1u);
}

TEST(Catalog, ReplayLinksFromHumanEpisodes) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  auto h = episode("ep-h", EpisodeKind::HumanDemo, "", kT0);
  h.object = "sponge_block";
  add_complete(c, h, 5);
  add_complete(c, episode("ep-r2", EpisodeKind::RobotReplay, "", kT0 + 2 * kNsPerSecond), 5);
  add_complete(c, episode("ep-r1", EpisodeKind::RobotReplay, "", kT0 + 1 * kNsPerSecond), 5);
  add_complete(c, episode("ep-b", EpisodeKind::Babbling, "", kT0 + 3 * kNsPerSecond), 5);

  EXPECT_TRUE(c.replays_of("ep-h").empty());
  EXPECT_FALSE(c.source_of("ep-r1"));
  c.link_replay("ep-h", "ep-r2", "map-babbling-v1");
  c.link_replay("ep-h", "ep-r1", "map-paired-v2");
  const auto replays = c.replays_of("ep-h");
  ASSERT_EQ(replays.size(), 2u);
  EXPECT_EQ(replays[0].replay_uid, "ep-r1");  // ordered by the replay's start
  EXPECT_EQ(replays[0].mapping_uid, "map-paired-v2");
  EXPECT_EQ(replays[1].replay_uid, "ep-r2");
  const auto source = c.source_of("ep-r2");
  ASSERT_TRUE(source);
  EXPECT_EQ(source->human_uid, "ep-h");
  EXPECT_EQ(source->mapping_uid, "map-babbling-v1");

  EXPECT_THROW(c.link_replay("ep-h", "ep-r1", "map-x"), ConfigError);    // already linked
  EXPECT_THROW(c.link_replay("ep-r1", "ep-h", "map-x"), ConfigError);    // swapped
  EXPECT_THROW(c.link_replay("ep-h", "ep-b", "map-x"), ConfigError);     // not a replay
  EXPECT_THROW(c.link_replay("ep-h", "ep-none", "map-x"), ConfigError);  // unknown

  // Emptying the bin of a replay removes its link; the human episode keeps the other.
  c.discard("ep-r1");
  c.empty_bin([](const EpisodeRecord&) {});
  ASSERT_EQ(c.replays_of("ep-h").size(), 1u);
  EXPECT_EQ(c.replays_of("ep-h")[0].replay_uid, "ep-r2");
  c.discard("ep-h");
  c.empty_bin([](const EpisodeRecord&) {});
  EXPECT_FALSE(c.source_of("ep-r2"));
}
