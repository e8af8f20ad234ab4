// Catalog schema version 4: dataset exports and the episodes each one holds,
// and the in-place upgrade of a version 3 catalog.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

using seedumi::test::TempDir;

constexpr TimeNs kT0 = 1'797'051'012'123'000'000;  // 2026-12-12T04:50:12.123Z
const std::string kSha(64, 'a');

// A finished human demo of 10 s, the index-th of the test.
std::string add_episode(Catalog& c, int index) {
  EpisodeRecord e;
  e.uid = make_episode_uid(kT0 + index * kNsPerSecond, static_cast<std::uint32_t>(index));
  e.kind = EpisodeKind::HumanDemo;
  e.task = "screw_driving";
  e.object = "rigid_block";
  e.started_ns = kT0 + index * 100 * kNsPerSecond;
  c.begin_episode(e);
  c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + 10 * kNsPerSecond,
                   "sessions/s/" + e.uid);
  return e.uid;
}

void add_mapping(Catalog& c, const std::string& uid) {
  MappingRecord m;
  m.uid = uid;
  m.rig = "sim";
  m.kind = "p_plus";
  m.relative_path = "mappings/" + uid;
  c.register_mapping(m);
}

DatasetExportRecord dataset(const std::string& uid, ExportFormat format, TimeNs started_ns,
                            ExportCondition condition = ExportCondition::T,
                            const std::string& mapping_uid = {}) {
  DatasetExportRecord x;
  x.uid = uid;
  x.format = format;
  x.condition = condition;
  x.mapping_uid = mapping_uid;
  x.path = "exports/" + uid;
  x.started_ns = started_ns;
  return x;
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

// Everything a reopening could change: the schema, the version and the rows.
std::string snapshot_of(const fs::path& file) {
  return raw_value(file,
                   "SELECT group_concat(type || name || ifnull(sql, ''), ';') FROM "
                   "(SELECT * FROM sqlite_schema ORDER BY name)") +
         "|" + raw_value(file, "PRAGMA user_version") + "|" +
         raw_value(file,
                   "SELECT group_concat(uid || status || episodes || frames || bytes || "
                   "ifnull(manifest_sha256, '-') || ifnull(finished_ns, '-'), ';') FROM "
                   "(SELECT * FROM dataset_exports ORDER BY uid)") +
         "|" +
         raw_value(file,
                   "SELECT group_concat(export_uid || episode_uid || dataset_episode_index "
                   "|| frames, ';') FROM (SELECT * FROM dataset_export_episodes "
                   "ORDER BY export_uid, dataset_episode_index)") +
         "|" + raw_value(file, "SELECT group_concat(uid, ';') FROM mapping_models");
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

std::vector<std::string> uids(const std::vector<DatasetExportRecord>& exports) {
  std::vector<std::string> out;
  for (const auto& x : exports) out.push_back(x.uid);
  return out;
}

// A catalog exactly as version 3 left it: the version 4 tables and indexes
// gone, user_version 3. It holds one mapping and one episode.
fs::path make_v3_catalog(const TempDir& dir, std::string& episode_uid) {
  const fs::path file = dir.path() / "catalog.sqlite";
  {
    Catalog c(file);
    add_mapping(c, "map-kept");
    c.activate_mapping("map-kept");
    episode_uid = add_episode(c, 1);
    c.set_episode_mapping(episode_uid, "map-kept");
  }
  raw_exec(file,
           "BEGIN; DROP TABLE eval_rollouts; DROP TABLE eval_cells; DROP TABLE eval_campaigns; "
           "DROP TABLE dataset_export_episodes; DROP TABLE dataset_exports; "
           "PRAGMA user_version = 3; COMMIT;");
  return file;
}

}  // namespace

TEST(CatalogExports, NamesAndUids) {
  EXPECT_EQ(make_export_uid(kT0, 0x1a2b), "exp-20261212T045012-123-00001a2b");
  EXPECT_LT(make_export_uid(kT0, 0xffffffffu), make_export_uid(kT0 + kNsPerMs, 0));
  EXPECT_THROW(make_export_uid(-1, 0), ConfigError);
  for (const auto f :
       {ExportFormat::LeRobot, ExportFormat::Act, ExportFormat::Robomimic, ExportFormat::Zarr}) {
    EXPECT_EQ(export_format_from_name(export_format_name(f)), f);
  }
  EXPECT_EQ(export_format_name(ExportFormat::LeRobot), "lerobot");
  EXPECT_EQ(export_format_name(ExportFormat::Zarr), "zarr");
  EXPECT_EQ(export_condition_name(ExportCondition::T), "T");
  EXPECT_EQ(export_condition_name(ExportCondition::PMinus), "P-");
  EXPECT_EQ(export_condition_from_name("P+"), ExportCondition::PPlus);
  EXPECT_EQ(export_status_name(ExportStatus::Writing), "writing");
  EXPECT_EQ(export_status_from_name("cancelled"), ExportStatus::Cancelled);
  EXPECT_FALSE(export_format_from_name("hdf5").has_value());
  EXPECT_FALSE(export_condition_from_name("t").has_value());
  EXPECT_TRUE(export_format_name(static_cast<ExportFormat>(0)).empty());
  EXPECT_TRUE(export_status_name(static_cast<ExportStatus>(9)).empty());
}

TEST(CatalogExports, RoundTripSurvivesReopening) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  const std::string uid = make_export_uid(kT0, 1);
  std::string a;
  std::string b;
  {
    Catalog c(file);
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    a = add_episode(c, 1);
    b = add_episode(c, 2);
    add_mapping(c, "map-p");
    DatasetExportRecord x = dataset(uid, ExportFormat::Act, kT0, ExportCondition::PPlus, "map-p");
    x.path = "/data/act/screw_driving";
    x.options_json = R"({"fps": 30})";
    x.notes = "first try";
    x.episodes = 99;  // ignored: set by finish_export
    c.begin_export(x);
    const auto writing = c.get_export(uid);
    ASSERT_TRUE(writing.has_value());
    EXPECT_EQ(writing->status, ExportStatus::Writing);
    EXPECT_EQ(writing->episodes, 0);
    EXPECT_FALSE(writing->finished_ns.has_value());
    EXPECT_TRUE(writing->manifest_sha256.empty());
    c.add_exported_episode(uid, b, 1, 300);
    c.add_exported_episode(uid, a, 0, 290);
    c.finish_export(uid, ExportStatus::Complete, 2, 590, 123'456, kSha, kT0 + kNsPerSecond);
  }
  Catalog c(file);
  const auto x = c.get_export(uid);
  ASSERT_TRUE(x.has_value());
  EXPECT_EQ(x->format, ExportFormat::Act);
  EXPECT_EQ(x->condition, ExportCondition::PPlus);
  EXPECT_EQ(x->mapping_uid, "map-p");
  EXPECT_EQ(x->path, "/data/act/screw_driving");
  EXPECT_EQ(x->status, ExportStatus::Complete);
  EXPECT_EQ(x->episodes, 2);
  EXPECT_EQ(x->frames, 590);
  EXPECT_EQ(x->bytes, 123'456);
  EXPECT_EQ(x->options_json, R"({"fps": 30})");
  EXPECT_EQ(x->manifest_sha256, kSha);
  EXPECT_EQ(x->started_ns, kT0);
  EXPECT_EQ(x->finished_ns, kT0 + kNsPerSecond);
  EXPECT_EQ(x->notes, "first try");
  const auto held = c.exported_episodes(uid);
  ASSERT_EQ(held.size(), 2u);  // in dataset order, not the order they were added
  EXPECT_EQ(held[0].episode_uid, a);
  EXPECT_EQ(held[0].dataset_episode_index, 0);
  EXPECT_EQ(held[0].frames, 290);
  EXPECT_EQ(held[1].episode_uid, b);
  EXPECT_EQ(held[1].export_uid, uid);
  EXPECT_FALSE(c.get_export("exp-unknown").has_value());
}

TEST(CatalogExports, DefaultsForAStartTimeOptionsAndAFailedRun) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  DatasetExportRecord x = dataset("exp-now", ExportFormat::Zarr, 0);
  x.options_json.clear();
  c.begin_export(x);
  const auto written = c.get_export("exp-now");
  ASSERT_TRUE(written.has_value());
  EXPECT_GT(written->started_ns, kT0 - 365 * 24 * 3600 * kNsPerSecond);  // realtime, not 0
  EXPECT_EQ(written->options_json, "{}");
  EXPECT_TRUE(written->mapping_uid.empty());
  c.finish_export("exp-now", ExportStatus::Failed, 0, 0, 0, "", written->started_ns);
  EXPECT_EQ(c.get_export("exp-now")->status, ExportStatus::Failed);
  EXPECT_TRUE(c.get_export("exp-now")->manifest_sha256.empty());
  EXPECT_EQ(c.get_export("exp-now")->finished_ns, written->started_ns);
}

TEST(CatalogExports, BadRequestsAreRefusedByNameAndChangeNothing) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  const std::string ep = add_episode(c, 1);
  add_mapping(c, "map-a");
  c.begin_export(dataset("exp-a", ExportFormat::LeRobot, kT0));

  const auto refuse = [&](const DatasetExportRecord& x, const std::string& expected) {
    const std::string why = error_of<ConfigError>([&] { c.begin_export(x); });
    EXPECT_NE(why.find(x.uid), std::string::npos) << why;
    EXPECT_NE(why.find(expected), std::string::npos) << why;
  };
  refuse(dataset("exp-a", ExportFormat::Act, kT0), "already in the catalog");
  refuse(dataset("exp-b", ExportFormat::Act, kT0, ExportCondition::PPlus, "map-nope"), "map-nope");
  refuse(dataset("exp-b", ExportFormat::Act, kT0, ExportCondition::PMinus), "needs the mapping");
  refuse(dataset("exp-b", ExportFormat::Act, kT0, ExportCondition::T, "map-a"), "map-a");
  refuse(dataset("exp-b", static_cast<ExportFormat>(7), kT0), "unknown format 7");
  refuse(dataset("exp-b", ExportFormat::Act, kT0, static_cast<ExportCondition>(0)),
         "unknown condition 0");
  DatasetExportRecord outside = dataset("exp-b", ExportFormat::Act, kT0);
  outside.path = "exports/../../elsewhere";
  refuse(outside, "inside it");
  outside.path.clear();
  refuse(outside, "path is empty");
  EXPECT_THROW(c.begin_export(dataset("../exp", ExportFormat::Act, kT0)), ConfigError);

  const auto refused_add = [&](const std::string& x, const std::string& e, std::int64_t index,
                               std::int64_t frames) {
    return error_of<ConfigError>([&] { c.add_exported_episode(x, e, index, frames); });
  };
  EXPECT_NE(refused_add("exp-nope", ep, 0, 1).find("exp-nope"), std::string::npos);
  EXPECT_NE(refused_add("exp-a", "ep-nope", 0, 1).find("ep-nope"), std::string::npos);
  EXPECT_NE(refused_add("exp-a", ep, -1, 1).find("exp-a"), std::string::npos);
  EXPECT_NE(refused_add("exp-a", ep, 0, -1).find("negative"), std::string::npos);
  c.add_exported_episode("exp-a", ep, 0, 100);
  EXPECT_NE(refused_add("exp-a", ep, 1, 1).find("already in export 'exp-a'"), std::string::npos);
  const std::string other = add_episode(c, 2);
  const std::string index_taken = refused_add("exp-a", other, 0, 1);
  EXPECT_NE(index_taken.find(ep), std::string::npos) << index_taken;  // who has index 0

  const auto refused_finish = [&](const std::string& x, ExportStatus s, const std::string& sha,
                                  TimeNs finished_ns) {
    return error_of<ConfigError>([&] { c.finish_export(x, s, 1, 100, 10, sha, finished_ns); });
  };
  EXPECT_NE(refused_finish("exp-nope", ExportStatus::Complete, kSha, kT0).find("exp-nope"),
            std::string::npos);
  EXPECT_NE(refused_finish("exp-a", ExportStatus::Writing, kSha, kT0).find("exp-a"),
            std::string::npos);
  EXPECT_NE(refused_finish("exp-a", ExportStatus::Complete, "ABC", kT0).find("SHA-256"),
            std::string::npos);
  EXPECT_NE(refused_finish("exp-a", ExportStatus::Complete, kSha, kT0 - 1).find("before it"),
            std::string::npos);
  EXPECT_THROW(c.finish_export("exp-a", ExportStatus::Complete, -1, 0, 0, kSha, kT0), ConfigError);
  EXPECT_EQ(c.get_export("exp-a")->status, ExportStatus::Writing);  // none of those changed it

  c.finish_export("exp-a", ExportStatus::Cancelled, 1, 100, 10, "", kT0 + 1);
  const std::string twice = refused_finish("exp-a", ExportStatus::Complete, kSha, kT0 + 2);
  EXPECT_NE(twice.find("exp-a"), std::string::npos) << twice;
  EXPECT_NE(twice.find("cancelled"), std::string::npos) << twice;
  const std::string late = refused_add("exp-a", other, 1, 1);
  EXPECT_NE(late.find("not writing"), std::string::npos) << late;

  EXPECT_EQ(uids(c.exports()), std::vector<std::string>{"exp-a"});
  EXPECT_EQ(c.exported_episodes("exp-a").size(), 1u);
  EXPECT_EQ(c.get_export("exp-a")->status, ExportStatus::Cancelled);
  EXPECT_NE(error_of<ConfigError>([&] { c.exported_episodes("exp-nope"); }).find("exp-nope"),
            std::string::npos);
}

TEST(CatalogExports, ListedNewestFirstAndByFormat) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  EXPECT_TRUE(c.exports().empty());
  c.begin_export(dataset("exp-2", ExportFormat::Zarr, kT0 + 2));
  c.begin_export(dataset("exp-1", ExportFormat::LeRobot, kT0 + 1));
  c.begin_export(dataset("exp-3", ExportFormat::LeRobot, kT0 + 3));
  c.begin_export(dataset("exp-3b", ExportFormat::Robomimic, kT0 + 3));  // same time: uid breaks it
  EXPECT_EQ(uids(c.exports()), (std::vector<std::string>{"exp-3b", "exp-3", "exp-2", "exp-1"}));
  EXPECT_EQ(uids(c.exports(ExportFormat::LeRobot)), (std::vector<std::string>{"exp-3", "exp-1"}));
  EXPECT_TRUE(c.exports(ExportFormat::Act).empty());
  EXPECT_TRUE(c.exports(static_cast<ExportFormat>(42)).empty());
}

TEST(CatalogExports, AnEpisodeKnowsWhichExportsItWentInto) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  const std::string a = add_episode(c, 1);
  const std::string b = add_episode(c, 2);
  const std::string never = add_episode(c, 3);
  add_mapping(c, "map-m");
  // A dataset, then an append to it: a second export with the same path whose
  // indices continue the dataset's.
  c.begin_export(dataset("exp-first", ExportFormat::LeRobot, kT0));
  c.add_exported_episode("exp-first", a, 0, 300);
  c.finish_export("exp-first", ExportStatus::Complete, 1, 300, 1'000, kSha, kT0 + 10);
  DatasetExportRecord append = dataset("exp-append", ExportFormat::LeRobot, kT0 + 20);
  append.path = c.get_export("exp-first")->path;
  c.begin_export(append);
  c.add_exported_episode("exp-append", b, 1, 310);
  c.finish_export("exp-append", ExportStatus::Complete, 1, 310, 1'100, kSha, kT0 + 30);
  c.begin_export(
      dataset("exp-zarr", ExportFormat::Zarr, kT0 + 40, ExportCondition::PMinus, "map-m"));
  c.add_exported_episode("exp-zarr", a, 0, 300);
  c.add_exported_episode("exp-zarr", b, 1, 310);

  const auto of_a = c.exports_of_episode(a);
  ASSERT_EQ(of_a.size(), 2u);
  EXPECT_EQ(of_a[0].dataset.uid, "exp-zarr");  // newest first, writing ones too
  EXPECT_EQ(of_a[0].dataset.status, ExportStatus::Writing);
  EXPECT_EQ(of_a[0].dataset.mapping_uid, "map-m");
  EXPECT_EQ(of_a[0].entry.export_uid, "exp-zarr");
  EXPECT_EQ(of_a[0].entry.episode_uid, a);
  EXPECT_EQ(of_a[1].dataset.uid, "exp-first");
  EXPECT_EQ(of_a[1].dataset.frames, 300);  // the export's own columns, not the episode's
  EXPECT_EQ(of_a[1].entry.dataset_episode_index, 0);
  const auto of_b = c.exports_of_episode(b);
  ASSERT_EQ(of_b.size(), 2u);
  EXPECT_EQ(of_b[1].dataset.uid, "exp-append");
  EXPECT_EQ(of_b[1].dataset.path, append.path);
  EXPECT_EQ(of_b[1].entry.dataset_episode_index, 1);
  EXPECT_EQ(of_b[1].entry.frames, 310);
  EXPECT_TRUE(c.exports_of_episode(never).empty());
  EXPECT_NE(error_of<ConfigError>([&] { c.exports_of_episode("ep-nope"); }).find("ep-nope"),
            std::string::npos);
}

TEST(CatalogExports, EmptyingTheBinForgetsWhereTheEpisodeWentButKeepsTheExport) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  Catalog c(file);
  const std::string gone = add_episode(c, 1);
  const std::string kept = add_episode(c, 2);
  c.begin_export(dataset("exp-a", ExportFormat::Robomimic, kT0));
  c.add_exported_episode("exp-a", gone, 0, 300);
  c.add_exported_episode("exp-a", kept, 1, 310);
  c.finish_export("exp-a", ExportStatus::Complete, 2, 610, 5'000, kSha, kT0 + 1);
  c.discard(gone);
  EXPECT_EQ(c.exports_of_episode(gone).size(), 1u);  // the bin keeps it until emptied
  EXPECT_EQ(c.empty_bin([](const EpisodeRecord&) {}), 1u);
  const auto held = c.exported_episodes("exp-a");
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(held[0].episode_uid, kept);
  EXPECT_EQ(c.get_export("exp-a")->episodes, 2);  // what the dataset on disk still holds
  // Removing an export by hand takes its episode rows with it (ON DELETE CASCADE).
  raw_exec(file, "PRAGMA foreign_keys = ON; DELETE FROM dataset_exports WHERE uid = 'exp-a'");
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM dataset_export_episodes"), "0");
}

TEST(CatalogExports, TheSchemaRefusesRowsTheApiWouldRefuse) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  { Catalog c(file); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  const auto insert = [&](const std::string& values) {
    const std::string sql =
        "INSERT INTO dataset_exports (uid, format, condition, mapping_uid, path, status, "
        "started_ns, finished_ns) VALUES (" +
        values + ")";
    return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  };
  EXPECT_EQ(insert("'x1', 'hdf5', 'T', NULL, 'p', 'writing', 1, NULL"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'x2', 'act', 'P+', NULL, 'p', 'writing', 1, NULL"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'x3', 'act', 'T', 'map', 'p', 'writing', 1, NULL"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'x4', 'act', 'T', NULL, 'p', 'complete', 1, NULL"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'x5', 'act', 'T', NULL, 'p', 'writing', 1, 2"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'x6', 'act', 'T', NULL, 'p', 'done', 1, 2"), SQLITE_CONSTRAINT);
  EXPECT_EQ(insert("'ok', 'act', 'T', NULL, 'p', 'complete', 1, 2"), SQLITE_OK);
  sqlite3_close(db);
}

TEST(CatalogExportsMigration, AVersion3CatalogIsUpgradedInPlaceAndKeepsItsMappings) {
  TempDir dir;
  std::string ep;
  const fs::path file = make_v3_catalog(dir, ep);
  ASSERT_EQ(raw_value(file, "PRAGMA user_version"), "3");
  ASSERT_EQ(table_count(file, "dataset_exports"), "0");
  {
    Catalog c(file);
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    const auto m = c.get_mapping("map-kept");
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->status, MappingStatus::Active);
    EXPECT_EQ(c.active_mapping("sim")->uid, "map-kept");
    EXPECT_EQ(c.get_episode(ep)->mapping_uid, "map-kept");
    EXPECT_TRUE(c.exports().empty());
    EXPECT_TRUE(c.exports_of_episode(ep).empty());
    c.begin_export(
        dataset("exp-after", ExportFormat::Act, kT0, ExportCondition::PPlus, "map-kept"));
    c.add_exported_episode("exp-after", ep, 0, 300);
  }
  EXPECT_EQ(raw_value(file, "PRAGMA user_version"), std::to_string(kCatalogSchemaVersion));
  for (const char* name : {"dataset_exports", "dataset_exports_by_start", "dataset_exports_by_path",
                           "dataset_export_episodes", "dataset_export_episodes_by_index",
                           "dataset_export_episodes_by_episode"}) {
    EXPECT_EQ(table_count(file, name), "1") << name;
  }
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM mapping_models"), "1");
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM episodes"), "1");
  EXPECT_EQ(raw_value(file, "SELECT count(*) FROM tasks"), "5");  // seeds not written again
  Catalog again(file);
  EXPECT_EQ(again.exports_of_episode(ep).size(), 1u);
}

TEST(CatalogExportsMigration, AFailedUpgradeLeavesTheVersion3CatalogAsItWas) {
  TempDir dir;
  std::string ep;
  const fs::path file = make_v3_catalog(dir, ep);
  // In the way of the migration's last statement: everything before it rolls back.
  raw_exec(file, "CREATE INDEX dataset_export_episodes_by_episode ON tasks(title)");
  EXPECT_THROW(Catalog{file}, Error);
  EXPECT_EQ(raw_value(file, "PRAGMA user_version"), "3");
  EXPECT_EQ(table_count(file, "dataset_exports"), "0");
  EXPECT_EQ(table_count(file, "dataset_export_episodes"), "0");
  EXPECT_EQ(raw_value(file, "SELECT uid FROM mapping_models"), "map-kept");
  raw_exec(file, "DROP INDEX dataset_export_episodes_by_episode");
  Catalog c(file);
  EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
}

TEST(CatalogExportsMigration, AVersion4CatalogOpenedAgainIsUnchanged) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  {
    Catalog c(file);
    const std::string ep = add_episode(c, 1);
    add_mapping(c, "map-a");
    c.begin_export(dataset("exp-a", ExportFormat::Zarr, kT0, ExportCondition::PMinus, "map-a"));
    c.add_exported_episode("exp-a", ep, 0, 300);
    c.finish_export("exp-a", ExportStatus::Complete, 1, 300, 10, kSha, kT0 + 1);
    c.begin_export(dataset("exp-b", ExportFormat::Act, kT0 + 2));
  }
  const std::string before = snapshot_of(file);
  ASSERT_NE(before.find("exp-a"), std::string::npos) << before;
  for (int open = 0; open < 2; ++open) {
    Catalog c(file);
    EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
    EXPECT_EQ(c.exports().size(), 2u);
  }
  EXPECT_EQ(snapshot_of(file), before);
}
