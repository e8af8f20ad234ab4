// Opening a catalog: file checks, integrity check, pragmas, schema migrations
// and the seed rows written once when the catalog is created.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <system_error>
#include <thread>

#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

using catalog_sql::Database;
using catalog_sql::Statement;

// PRAGMA application_id: "SEED" in ASCII. Marks the file as ours, so a foreign
// SQLite database is refused instead of having our tables added to it.
constexpr std::int64_t kApplicationId = 0x53454544;

constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE tasks (
  name TEXT PRIMARY KEY NOT NULL,
  title TEXT NOT NULL,
  description TEXT NOT NULL DEFAULT ''
);
CREATE TABLE objects (
  name TEXT PRIMARY KEY NOT NULL,
  title TEXT NOT NULL,
  size TEXT NOT NULL DEFAULT '',
  shape TEXT NOT NULL DEFAULT '',
  stiffness TEXT NOT NULL DEFAULT '',
  grasp_type TEXT NOT NULL DEFAULT '',
  description TEXT NOT NULL DEFAULT ''
);
CREATE TABLE operators (
  name TEXT PRIMARY KEY NOT NULL,
  created_ns INTEGER NOT NULL
);
CREATE TABLE sessions (
  uid TEXT PRIMARY KEY NOT NULL,
  started_ns INTEGER NOT NULL,
  ended_ns INTEGER,
  operator TEXT REFERENCES operators(name),
  station TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT ''
);
CREATE TABLE episodes (
  id INTEGER PRIMARY KEY,
  uid TEXT NOT NULL UNIQUE,
  session_uid TEXT REFERENCES sessions(uid),
  kind TEXT NOT NULL
    CHECK (kind IN ('human_demo', 'robot_replay', 'babbling', 'teleoperation', 'rollout')),
  task TEXT REFERENCES tasks(name),
  object TEXT REFERENCES objects(name),
  operator TEXT REFERENCES operators(name),
  started_ns INTEGER NOT NULL,
  ended_ns INTEGER,
  status TEXT NOT NULL CHECK (status IN ('recording', 'complete', 'recovered', 'discarded')),
  status_before_discard TEXT CHECK (status_before_discard IN ('complete', 'recovered')),
  success INTEGER CHECK (success IN (0, 1)),
  trim_in_ns INTEGER CHECK (trim_in_ns >= 0),
  trim_out_ns INTEGER CHECK (trim_out_ns >= 0),
  notes TEXT NOT NULL DEFAULT '',
  relative_path TEXT,
  mapping_uid TEXT,
  created_ns INTEGER NOT NULL,
  updated_ns INTEGER NOT NULL,
  CHECK (trim_in_ns IS NULL OR trim_out_ns IS NULL OR trim_in_ns < trim_out_ns),
  CHECK ((status = 'discarded') = (status_before_discard IS NOT NULL))
);
CREATE INDEX episodes_by_start ON episodes(started_ns);
CREATE INDEX episodes_by_status ON episodes(status, started_ns);
CREATE INDEX episodes_by_session ON episodes(session_uid);
CREATE INDEX episodes_by_task ON episodes(task, started_ns);
CREATE INDEX episodes_by_object ON episodes(object, started_ns);
CREATE TABLE episode_links (
  human_uid TEXT NOT NULL REFERENCES episodes(uid) ON DELETE CASCADE,
  replay_uid TEXT NOT NULL UNIQUE REFERENCES episodes(uid) ON DELETE CASCADE,
  mapping_uid TEXT,
  created_ns INTEGER NOT NULL,
  PRIMARY KEY (human_uid, replay_uid),
  CHECK (human_uid <> replay_uid)
);
)sql";

// Reviewers' timeline markers; they go with their episode (empty_bin).
constexpr const char* kSchemaV2 = R"sql(
CREATE TABLE episode_markers (
  id INTEGER PRIMARY KEY,
  episode_uid TEXT NOT NULL REFERENCES episodes(uid) ON DELETE CASCADE,
  t_ns INTEGER NOT NULL CHECK (t_ns >= 0),
  label TEXT NOT NULL DEFAULT '',
  created_ns INTEGER NOT NULL
);
CREATE INDEX episode_markers_by_episode ON episode_markers(episode_uid, t_ns);
)sql";

// Fitted encoder-to-command mappings. At most one active per rig (the partial
// unique index); a model that failed validation can only be 'rejected'.
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE mapping_models (
  uid TEXT PRIMARY KEY NOT NULL,
  rig TEXT NOT NULL,
  kind TEXT NOT NULL,
  relative_path TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('candidate', 'active', 'retired', 'rejected')),
  validation TEXT NOT NULL CHECK (validation IN ('passed', 'failed')),
  metrics_json TEXT NOT NULL DEFAULT '{}',
  parent_uid TEXT REFERENCES mapping_models(uid),
  notes TEXT NOT NULL DEFAULT '',
  created_ns INTEGER NOT NULL,
  activated_ns INTEGER,
  CHECK (status <> 'active' OR validation = 'passed')
);
CREATE UNIQUE INDEX mapping_models_one_active_per_rig ON mapping_models(rig) WHERE status = 'active';
CREATE INDEX mapping_models_by_rig ON mapping_models(rig, created_ns);
)sql";

// Datasets written for policy trainers, and which episodes each one holds.
// A T dataset is built from human demos alone; P- and P+ ones through a
// mapping, which the CHECK makes them name. Only a finished export has a
// finished_ns. Appending to a dataset is a new row with the same path.
constexpr const char* kSchemaV4 = R"sql(
CREATE TABLE dataset_exports (
  uid TEXT PRIMARY KEY NOT NULL,
  format TEXT NOT NULL CHECK (format IN ('lerobot', 'act', 'robomimic', 'zarr')),
  condition TEXT NOT NULL CHECK (condition IN ('T', 'P-', 'P+')),
  mapping_uid TEXT REFERENCES mapping_models(uid),
  path TEXT NOT NULL CHECK (path <> ''),
  status TEXT NOT NULL CHECK (status IN ('writing', 'complete', 'failed', 'cancelled')),
  episodes INTEGER NOT NULL DEFAULT 0 CHECK (episodes >= 0),
  frames INTEGER NOT NULL DEFAULT 0 CHECK (frames >= 0),
  bytes INTEGER NOT NULL DEFAULT 0 CHECK (bytes >= 0),
  options_json TEXT NOT NULL DEFAULT '{}',
  manifest_sha256 TEXT,
  started_ns INTEGER NOT NULL,
  finished_ns INTEGER,
  notes TEXT NOT NULL DEFAULT '',
  CHECK ((condition = 'T') = (mapping_uid IS NULL)),
  CHECK ((status = 'writing') = (finished_ns IS NULL))
);
CREATE INDEX dataset_exports_by_start ON dataset_exports(started_ns);
CREATE INDEX dataset_exports_by_path ON dataset_exports(path, started_ns);
CREATE TABLE dataset_export_episodes (
  export_uid TEXT NOT NULL REFERENCES dataset_exports(uid) ON DELETE CASCADE,
  episode_uid TEXT NOT NULL REFERENCES episodes(uid),
  dataset_episode_index INTEGER NOT NULL CHECK (dataset_episode_index >= 0),
  frames INTEGER NOT NULL CHECK (frames >= 0),
  PRIMARY KEY (export_uid, episode_uid)
);
CREATE UNIQUE INDEX dataset_export_episodes_by_index
  ON dataset_export_episodes(export_uid, dataset_episode_index);
CREATE INDEX dataset_export_episodes_by_episode ON dataset_export_episodes(episode_uid);
)sql";

// Evaluation campaigns (core/eval): the definition as JSON, one row per task x
// backbone x condition cell, and the rollout episodes filed for each cell, so
// a killed run resumes with what is missing. A rollout leaves its campaign
// when its episode is deleted (the cascade); cells go with their campaign.
constexpr const char* kSchemaV5 = R"sql(
CREATE TABLE eval_campaigns (
  name TEXT PRIMARY KEY NOT NULL,
  definition_json TEXT NOT NULL,
  created_ns INTEGER NOT NULL
);
CREATE TABLE eval_cells (
  id INTEGER PRIMARY KEY,
  campaign TEXT NOT NULL REFERENCES eval_campaigns(name) ON DELETE CASCADE,
  task TEXT NOT NULL,
  backbone TEXT NOT NULL,
  condition TEXT NOT NULL CHECK (condition IN ('T', 'P-', 'P+')),
  policy TEXT NOT NULL,
  rollouts INTEGER NOT NULL CHECK (rollouts >= 1),
  UNIQUE (campaign, task, backbone, condition)
);
CREATE TABLE eval_rollouts (
  cell_id INTEGER NOT NULL REFERENCES eval_cells(id) ON DELETE CASCADE,
  episode_uid TEXT NOT NULL UNIQUE REFERENCES episodes(uid) ON DELETE CASCADE,
  end_reason TEXT NOT NULL,
  filed_ns INTEGER NOT NULL
);
CREATE INDEX eval_rollouts_by_cell ON eval_rollouts(cell_id, filed_ns);
)sql";

// The paper's evaluation tasks (section 5.1).
const std::array<TaskRecord, 5> kSeedTasks{{
    {"screw_driving", "Screw Driving",
     "Grasp an electric screwdriver, align the bit with a screw head, and maintain axial "
     "pressure and a stable grasp during driving."},
    {"airpods_insertion", "AirPods Case Insertion",
     "Pick up an AirPod and insert it into its charging case using index-middle finger "
     "coordination; the case magnets assist final alignment."},
    {"ball_throwing", "Ball Basket Throwing",
     "Grasp a ball from the table, lift it, and release it into a target basket, requiring "
     "accurate grasp-to-release timing."},
    {"table_cleaning", "Table Cleaning",
     "Extract a tissue, wipe the tabletop under sustained contact, and discard the tissue."},
    {"air_freshener_spray", "Air Freshener Spray",
     "Securely grasp a spray can and initiate a downward actuator press through coordinated "
     "multi-finger support and thumb motion."},
}};

// Paired-calibration objects differing in size, shape, stiffness and grasp
// type (paper section 5.1). The simulated rig uses the same names.
const std::array<ObjectRecord, 5> kSeedObjects{{
    {"rigid_block", "Rigid Block", "40 mm cube", "cube", "rigid", "tripod precision",
     "40 mm wooden cube"},
    {"marker_pen", "Marker Pen", "12 mm x 130 mm", "cylinder", "rigid", "pinch",
     "12 mm diameter, 130 mm long rigid marker pen"},
    {"rubber_ball", "Rubber Ball", "65 mm diameter", "sphere", "medium", "spherical",
     "65 mm rubber ball of medium stiffness"},
    {"foam_cylinder", "Foam Cylinder", "60 mm x 120 mm", "cylinder", "soft", "power",
     "60 mm diameter, 120 mm long soft foam cylinder"},
    {"sponge_block", "Sponge Block", "90 x 60 x 40 mm", "box", "very soft", "lateral/palmar",
     "90 x 60 x 40 mm very soft sponge"},
}};

void insert_task(Database& db, const TaskRecord& task) {
  Statement insert(db, "INSERT INTO tasks (name, title, description) VALUES (?, ?, ?)");
  insert.bind_text(1, task.name).bind_text(2, task.title).bind_text(3, task.description).run();
}

void insert_object(Database& db, const ObjectRecord& object) {
  Statement insert(db,
                   "INSERT INTO objects (name, title, size, shape, stiffness, grasp_type, "
                   "description) VALUES (?, ?, ?, ?, ?, ?, ?)");
  insert.bind_text(1, object.name)
      .bind_text(2, object.title)
      .bind_text(3, object.size)
      .bind_text(4, object.shape)
      .bind_text(5, object.stiffness)
      .bind_text(6, object.grasp_type)
      .bind_text(7, object.description)
      .run();
}

void migrate_to_v1(Database& db) {
  db.exec(kSchemaV1, "creating the schema");
  for (const auto& task : kSeedTasks) insert_task(db, task);
  for (const auto& object : kSeedObjects) insert_object(db, object);
  // Pragmas take no bound parameters; the value is a compile-time constant.
  db.exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
          "marking the file as a catalog");
}

void migrate_to_v2(Database& db) {
  db.exec(kSchemaV2, "adding the episode_markers table");
}

void migrate_to_v3(Database& db) {
  db.exec(kSchemaV3, "adding the mapping_models table");
}

void migrate_to_v4(Database& db) {
  db.exec(kSchemaV4, "adding the dataset_exports and dataset_export_episodes tables");
}

void migrate_to_v5(Database& db) {
  db.exec(kSchemaV5, "adding the eval_campaigns, eval_cells and eval_rollouts tables");
}

// Each migration brings the schema from version - 1 to version, in its own
// transaction with the new user_version (see migrate()): a new catalog runs
// them all, an older one the missing ones, and a failing step leaves the
// catalog at the version before it. A new version appends one line here and
// bumps kCatalogSchemaVersion.
struct Migration {
  int version;
  void (*apply)(Database&);
};
constexpr std::array kMigrations{
    Migration{1, &migrate_to_v1}, Migration{2, &migrate_to_v2}, Migration{3, &migrate_to_v3},
    Migration{4, &migrate_to_v4}, Migration{5, &migrate_to_v5},
};
static_assert(kMigrations.back().version == kCatalogSchemaVersion);
constexpr bool migrations_are_consecutive() {
  for (std::size_t i = 0; i < kMigrations.size(); ++i) {
    if (kMigrations[i].version != static_cast<int>(i) + 1) return false;
  }
  return true;
}
static_assert(migrations_are_consecutive(), "one migration per version, from 1, in order");

std::int64_t pragma_int(Database& db, const char* sql,
                        std::string_view doing = "reading a setting") {
  Statement query(db, sql, doing);
  return query.step() ? query.column_int64(0) : 0;
}

std::string pragma_text(Database& db, const char* sql,
                        std::string_view doing = "reading a setting") {
  Statement query(db, sql, doing);
  return query.step() ? query.column_text(0) : std::string();
}

void check_location(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  const std::string name = "'" + file.string() + "'";
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  const auto folder_status = fs::status(folder, ec);
  if (!fs::exists(folder_status)) {
    throw IoError("cannot open catalog " + name + ": folder '" + folder.string() +
                  "' does not exist");
  }
  if (!fs::is_directory(folder_status)) {
    throw IoError("cannot open catalog " + name + ": '" + folder.string() + "' is not a folder");
  }
  // WAL keeps -wal and -shm files beside the catalog, so the folder must be
  // writable even when the file itself is.
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw IoError("cannot open catalog " + name + ": folder '" + folder.string() +
                  "' is not writable");
  }
  const auto file_status = fs::status(file, ec);
  if (fs::exists(file_status)) {
    if (!fs::is_regular_file(file_status)) {
      throw IoError("cannot open catalog " + name + ": it is not a regular file");
    }
    if (::access(file.c_str(), R_OK | W_OK) != 0) {
      throw IoError("cannot open catalog " + name + ": the file is not readable and writable");
    }
  }
}

// Read-only checks before anything is written, so a damaged or foreign file
// is reported and left exactly as it was.
void validate_existing(Database& db) {
  catalog_sql::ReadTransaction snapshot(db);
  const std::int64_t version = pragma_int(db, "PRAGMA user_version", "reading the file header");
  const std::int64_t application_id =
      pragma_int(db, "PRAGMA application_id", "reading the file header");
  if (version > kCatalogSchemaVersion) {
    throw FormatError("catalog " + db.name() + " has schema version " + std::to_string(version) +
                      ", newer than the version " + std::to_string(kCatalogSchemaVersion) +
                      " this build understands; open it with a newer SEED-UMI Studio");
  }
  if (version < 0) {
    throw FormatError("catalog " + db.name() + " has an invalid schema version " +
                      std::to_string(version));
  }
  if (version > 0 && application_id != kApplicationId) {
    throw FormatError(db.name() + " is a SQLite database of another application (application_id " +
                      std::to_string(application_id) + "), not a SEED-UMI catalog");
  }
  if (version == 0 &&
      pragma_int(db, "SELECT count(*) FROM sqlite_schema", "reading the schema") > 0) {
    throw FormatError(db.name() +
                      " is a SQLite database with tables but no catalog schema version; "
                      "refusing to modify it");
  }

  Statement check(db, "PRAGMA quick_check(8)", "checking integrity");
  std::string problems;
  while (check.step()) {
    std::string line = check.column_text(0);
    if (line == "ok") continue;
    // Rows may hold several lines, headed "*** in database main ***".
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t end = std::min(line.find('\n', start), line.size());
      const std::string part = line.substr(start, end - start);
      if (!part.empty() && part.rfind("***", 0) != 0) {
        problems += (problems.empty() ? "" : "; ") + part;
      }
      start = end + 1;
    }
  }
  if (!problems.empty()) {
    throw FormatError("catalog " + db.name() + " is corrupt (integrity check: " + problems +
                      "); restore it from a backup or rebuild it from the episode folders");
  }
}

// Switching to WAL needs an exclusive lock, and SQLite answers SQLITE_BUSY at
// once, without its busy handler, while another connection reads: that
// happens when two processes create the catalog together. WAL is persistent,
// so only the first opening switches; it retries within the busy timeout.
std::string switch_to_wal(Database& db) {
  std::string mode = pragma_text(db, "PRAGMA journal_mode", "reading the journal mode");
  if (mode == "wal") return mode;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(db.busy_timeout_ms());
  for (;;) {
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db.handle(), "PRAGMA journal_mode = WAL", -1, &stmt, nullptr);
    if (rc == SQLITE_OK) rc = sqlite3_step(stmt);
    if (rc == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(stmt, 0);
      mode = text ? reinterpret_cast<const char*>(text) : "";
      rc = SQLITE_OK;
    }
    sqlite3_finalize(stmt);
    if (rc == SQLITE_OK) return mode;
    if ((rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline) {
      db.fail(rc, "switching to write-ahead logging");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void configure(Database& db) {
  db.exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
  // The catalog may come from a user's disk: never run schema-defined functions.
  db.exec("PRAGMA trusted_schema = OFF", "configuring the connection");
  db.exec("PRAGMA cell_size_check = ON", "configuring the connection");
  const std::string mode = switch_to_wal(db);
  if (mode != "wal") {
    throw IoError("catalog " + db.name() + " cannot use write-ahead logging (journal mode is '" +
                  mode + "'); is it on a network or read-only file system?");
  }
  // NORMAL is durable across application crashes in WAL mode; only a power
  // loss may drop the last commits, never corrupt the file.
  db.exec("PRAGMA synchronous = NORMAL", "configuring the connection");
}

void migrate(Database& db) {
  for (const auto& migration : kMigrations) {
    // Re-read inside the write lock: another process may have migrated since.
    catalog_sql::Transaction tx(db);
    if (pragma_int(db, "PRAGMA user_version", "reading the schema version") >= migration.version)
      continue;
    migration.apply(db);
    db.exec(("PRAGMA user_version = " + std::to_string(migration.version)).c_str(),
            "recording the schema version");
    tx.commit();
  }
}

}  // namespace

Catalog::Catalog(std::filesystem::path file, CatalogOptions options) {
  check_location(file);
  if (options.busy_timeout_ms < 0) {
    throw ConfigError("catalog '" + file.string() + "': busy timeout must be >= 0 ms");
  }
  auto impl = std::make_unique<Impl>(std::move(file), options);
  if (sqlite3_db_readonly(impl->db.handle(), "main") == 1) {
    throw IoError("catalog " + impl->db.name() + " is read-only");
  }
  validate_existing(impl->db);
  configure(impl->db);
  migrate(impl->db);
  impl_ = std::move(impl);
}

Catalog::~Catalog() = default;
Catalog::Catalog(Catalog&&) noexcept = default;
Catalog& Catalog::operator=(Catalog&&) noexcept = default;

const std::filesystem::path& Catalog::path() const {
  return impl_->path;
}

int Catalog::schema_version() const {
  return static_cast<int>(pragma_int(impl_->db, "PRAGMA user_version"));
}

std::string Catalog::journal_mode() const {
  return pragma_text(impl_->db, "PRAGMA journal_mode");
}

void Catalog::add_task(const TaskRecord& task) {
  catalog_detail::check_identifier("task name", task.name);
  catalog_sql::Transaction tx(impl_->db);
  Statement exists(impl_->db, "SELECT 1 FROM tasks WHERE name = ?");
  exists.bind_text(1, task.name);
  if (exists.step()) {
    throw ConfigError("catalog " + impl_->db.name() + " already has a task '" + task.name + "'");
  }
  TaskRecord row = task;
  if (row.title.empty()) row.title = row.name;
  insert_task(impl_->db, row);
  tx.commit();
}

void Catalog::add_object(const ObjectRecord& object) {
  catalog_detail::check_identifier("object name", object.name);
  catalog_sql::Transaction tx(impl_->db);
  Statement exists(impl_->db, "SELECT 1 FROM objects WHERE name = ?");
  exists.bind_text(1, object.name);
  if (exists.step()) {
    throw ConfigError("catalog " + impl_->db.name() + " already has an object '" + object.name +
                      "'");
  }
  ObjectRecord row = object;
  if (row.title.empty()) row.title = row.name;
  insert_object(impl_->db, row);
  tx.commit();
}

std::vector<TaskRecord> Catalog::tasks() const {
  // rowid order keeps the paper's order for the seeds, then insertion order.
  Statement query(impl_->db, "SELECT name, title, description FROM tasks ORDER BY rowid");
  std::vector<TaskRecord> out;
  while (query.step()) {
    out.push_back({query.column_text(0), query.column_text(1), query.column_text(2)});
  }
  return out;
}

std::vector<ObjectRecord> Catalog::objects() const {
  Statement query(impl_->db,
                  "SELECT name, title, size, shape, stiffness, grasp_type, description "
                  "FROM objects ORDER BY rowid");
  std::vector<ObjectRecord> out;
  while (query.step()) {
    out.push_back({query.column_text(0), query.column_text(1), query.column_text(2),
                   query.column_text(3), query.column_text(4), query.column_text(5),
                   query.column_text(6)});
  }
  return out;
}

}  // namespace seedumi
