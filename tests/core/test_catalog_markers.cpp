// Catalog schema version 2: reviewers' timeline markers, and the in-place,
// transactional upgrade of a version 1 catalog.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

using seedumi::test::TempDir;

constexpr TimeNs kT0 = 1'797'051'012'123'000'000;  // 2026-12-12T04:50:12.123Z
constexpr TimeNs kMs = 1'000'000;

// A finished human demo of `seconds` seconds.
std::string add_episode(Catalog& c, int index, TimeNs seconds) {
  EpisodeRecord e;
  e.uid = make_episode_uid(kT0 + index * kNsPerSecond, static_cast<std::uint32_t>(index));
  e.kind = EpisodeKind::HumanDemo;
  e.task = "screw_driving";
  e.object = "rigid_block";
  e.started_ns = kT0 + index * 100 * kNsPerSecond;
  c.begin_episode(e);
  c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + seconds * kNsPerSecond,
                   "sessions/s/" + e.uid);
  return e.uid;
}

// SQL on the file through a connection of its own (no Catalog).
void raw_exec(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

std::string raw_value(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(stmt, 0);
    out = text ? reinterpret_cast<const char*>(text) : "";
  } else {
    ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return out;
}

std::string table_count(const fs::path& file, const std::string& name) {
  return raw_value(file, "SELECT count(*) FROM sqlite_schema WHERE name = '" + name + "'");
}

// A catalog exactly as version 1 left it: the tables and indexes of versions
// 2 to 4 gone, user_version 1. `uid` is one finished 10 s episode in it.
fs::path make_v1_catalog(const TempDir& dir, std::string& uid) {
  const fs::path file = dir.path() / "catalog.sqlite";
  {
    Catalog c(file);
    uid = add_episode(c, 1, 10);
    c.set_notes(uid, "kept across the upgrade");
    c.set_trim(uid, 2 * kNsPerSecond, std::nullopt);
  }
  raw_exec(file,
           "BEGIN; DROP TABLE eval_rollouts; DROP TABLE eval_cells; DROP TABLE eval_campaigns; "
           "DROP INDEX episode_markers_by_episode; DROP TABLE episode_markers; "
           "DROP TABLE dataset_export_episodes; DROP TABLE dataset_exports; "
           "DROP TABLE mapping_models; PRAGMA user_version = 1; COMMIT;");
  return file;
}

template <class E, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

}  // namespace

TEST(CatalogMarkers, AddListAndRemoveInTimeOrder) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  std::string uid;
  std::string other;
  std::int64_t late = 0;
  {
    Catalog c(file);
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    uid = add_episode(c, 1, 10);
    other = add_episode(c, 2, 10);
    EXPECT_TRUE(c.markers_of(uid).empty());
    late = c.add_marker(uid, 7'500 * kMs, "slip");
    const std::int64_t early = c.add_marker(uid, 1'250 * kMs, "grasp");
    const std::int64_t same_time = c.add_marker(uid, 1'250 * kMs, "");
    c.add_marker(other, 0, "start");
    c.add_marker(uid, 10 * kNsPerSecond, "the very end");  // the end itself is inside
    EXPECT_NE(late, early);
    const auto m = c.markers_of(uid);
    ASSERT_EQ(m.size(), 4u);
    EXPECT_EQ(m[0].id, early);
    EXPECT_EQ(m[0].t_ns, 1'250 * kMs);
    EXPECT_EQ(m[0].label, "grasp");
    EXPECT_EQ(m[0].episode_uid, uid);
    EXPECT_GT(m[0].created_ns, kT0 - 365 * 24 * 3600 * kNsPerSecond);  // realtime, not 0
    EXPECT_EQ(m[1].id, same_time);  // same time: in the order they were added
    EXPECT_EQ(m[1].label, "");
    EXPECT_EQ(m[2].label, "slip");
    EXPECT_EQ(m[3].t_ns, 10 * kNsPerSecond);
    c.remove_marker(uid, early);
    ASSERT_EQ(c.markers_of(uid).size(), 3u);
    EXPECT_EQ(c.markers_of(uid)[0].id, same_time);
    EXPECT_EQ(c.markers_of(other).size(), 1u);
  }
  // Persisted: a new connection (a later studio run) sees them.
  Catalog again(file);
  const auto m = again.markers_of(uid);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[1].id, late);
  EXPECT_EQ(m[1].t_ns, 7'500 * kMs);
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM episode_markers"), "4");
}

TEST(CatalogMarkers, BadRequestsAreConfigErrorsThatChangeNothing) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  const std::string uid = add_episode(c, 1, 10);
  const std::string other = add_episode(c, 2, 10);
  const std::int64_t id = c.add_marker(uid, kNsPerSecond, "one");
  const std::int64_t other_id = c.add_marker(other, kNsPerSecond, "theirs");

  EXPECT_NE(error_of<ConfigError>([&] { c.add_marker("ep-unknown", 0, ""); }).find("ep-unknown"),
            std::string::npos);
  EXPECT_NE(error_of<ConfigError>([&] { c.markers_of("ep-unknown"); }).find("ep-unknown"),
            std::string::npos);
  EXPECT_NE(error_of<ConfigError>([&] { c.remove_marker("ep-unknown", id); }).find("ep-unknown"),
            std::string::npos);
  EXPECT_NE(error_of<ConfigError>([&] { c.add_marker(uid, -1, ""); }).find("before the start"),
            std::string::npos);
  const std::string after =
      error_of<ConfigError>([&] { c.add_marker(uid, 10 * kNsPerSecond + 1, ""); });
  EXPECT_NE(after.find("after the end"), std::string::npos) << after;
  EXPECT_NE(after.find(uid), std::string::npos) << after;
  EXPECT_THROW(c.add_marker(uid, 0, std::string(Catalog::kMaxMarkerLabelBytes + 1, 'x')),
               ConfigError);
  c.add_marker(uid, 0, std::string(Catalog::kMaxMarkerLabelBytes, 'x'));  // the limit itself fits
  // Another episode's marker, or one already removed, is not this episode's.
  EXPECT_NE(
      error_of<ConfigError>([&] { c.remove_marker(uid, other_id); }).find(std::to_string(other_id)),
      std::string::npos);
  c.remove_marker(uid, id);
  EXPECT_THROW(c.remove_marker(uid, id), ConfigError);
  EXPECT_EQ(c.markers_of(uid).size(), 1u);
  EXPECT_EQ(c.markers_of(other).size(), 1u);
}

TEST(CatalogMarkers, AnEpisodeStillRecordingTakesAnyTimeFromItsStart) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  EpisodeRecord e;
  e.uid = make_episode_uid(kT0, 7);
  e.kind = EpisodeKind::Babbling;
  e.started_ns = kT0;
  c.begin_episode(e);
  c.add_marker(e.uid, 3600 * kNsPerSecond, "no end known yet");
  EXPECT_THROW(c.add_marker(e.uid, -5, ""), ConfigError);
  EXPECT_EQ(c.markers_of(e.uid).size(), 1u);
}

TEST(CatalogMarkers, EmptyingTheBinRemovesTheEpisodesMarkers) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  Catalog c(file);
  const std::string gone = add_episode(c, 1, 10);
  const std::string kept = add_episode(c, 2, 10);
  c.add_marker(gone, kNsPerSecond, "a");
  c.add_marker(gone, 2 * kNsPerSecond, "b");
  c.add_marker(kept, kNsPerSecond, "c");
  c.discard(gone);
  EXPECT_EQ(c.markers_of(gone).size(), 2u);  // the bin keeps them until it is emptied
  EXPECT_EQ(c.empty_bin([](const EpisodeRecord&) {}), 1u);
  EXPECT_THROW(c.markers_of(gone), ConfigError);
  EXPECT_EQ(c.markers_of(kept).size(), 1u);
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM episode_markers"), "1");
}

TEST(CatalogMigration, AVersion1CatalogIsUpgradedInPlace) {
  TempDir dir;
  std::string uid;
  const fs::path file = make_v1_catalog(dir, uid);
  ASSERT_EQ(raw_value(file, "PRAGMA user_version"), "1");
  ASSERT_EQ(table_count(file, "episode_markers"), "0");
  ASSERT_EQ(table_count(file, "dataset_exports"), "0");
  {
    Catalog c(file);
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    const auto e = c.get_episode(uid);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->notes, "kept across the upgrade");
    EXPECT_EQ(e->trim_in_ns, 2 * kNsPerSecond);
    EXPECT_EQ(c.tasks().size(), 5u);  // seeds are not written again
    EXPECT_TRUE(c.markers_of(uid).empty());
    c.add_marker(uid, 3 * kNsPerSecond, "after the upgrade");
    EXPECT_TRUE(c.exports_of_episode(uid).empty());
  }
  EXPECT_EQ(raw_value(file, "PRAGMA user_version"), std::to_string(kCatalogSchemaVersion));
  EXPECT_EQ(table_count(file, "episode_markers"), "1");
  EXPECT_EQ(table_count(file, "episode_markers_by_episode"), "1");
  // Every later step ran too (versions 3 and 4).
  EXPECT_EQ(table_count(file, "mapping_models"), "1");
  EXPECT_EQ(table_count(file, "dataset_exports"), "1");
  EXPECT_EQ(table_count(file, "dataset_export_episodes"), "1");
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM episodes"), "1");
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM tasks"), "5");
  // Opening again migrates nothing more.
  Catalog again(file);
  EXPECT_EQ(again.schema_version(), kCatalogSchemaVersion);
  EXPECT_EQ(again.markers_of(uid).size(), 1u);
}

TEST(CatalogMigration, AFailedUpgradeLeavesTheVersion1CatalogAsItWas) {
  TempDir dir;
  std::string uid;
  const fs::path file = make_v1_catalog(dir, uid);
  // Something in the way of the migration's second statement (the index):
  // the first (the table) must be rolled back with it.
  raw_exec(file, "CREATE INDEX episode_markers_by_episode ON tasks(title)");
  EXPECT_THROW(Catalog{file}, Error);
  EXPECT_EQ(raw_value(file, "PRAGMA user_version"), "1");
  EXPECT_EQ(table_count(file, "episode_markers"), "0");
  EXPECT_EQ(raw_value(file, "SELECT notes FROM episodes"), "kept across the upgrade");
  // With the obstacle gone, the same file upgrades.
  raw_exec(file, "DROP INDEX episode_markers_by_episode");
  Catalog c(file);
  EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
  c.add_marker(uid, 0, "");
}

TEST(CatalogMigration, ANewerCatalogIsStillRefused) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  { Catalog c(file); }
  const std::string newer = std::to_string(kCatalogSchemaVersion + 1);
  raw_exec(file, "PRAGMA user_version = " + newer);
  const std::string why = error_of<FormatError>([&] { Catalog c(file); });
  EXPECT_NE(why.find("schema version " + newer), std::string::npos) << why;
  EXPECT_NE(why.find(file.string()), std::string::npos) << why;
  EXPECT_EQ(raw_value(file, "PRAGMA user_version"), newer);
}
