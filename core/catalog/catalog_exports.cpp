// Dataset exports (schema version 4): each run of an exporter, its outcome,
// and which catalog episodes it put where in the dataset.
#include <filesystem>
#include <string>

#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

using catalog_sql::Database;
using catalog_sql::Statement;
using catalog_sql::Transaction;
using namespace catalog_detail;

namespace {

constexpr const char* kExportColumns =
    "uid, format, condition, mapping_uid, path, status, episodes, frames, bytes, options_json, "
    "manifest_sha256, started_ns, finished_ns, notes";

// Columns 0..13 as kExportColumns lists them.
DatasetExportRecord read_export(const Database& db, const Statement& row) {
  DatasetExportRecord x;
  x.uid = row.column_text(0);
  // The CHECK constraints keep these valid; a hand-edited file may not.
  const auto format = export_format_from_name(row.column_text(1));
  const auto condition = export_condition_from_name(row.column_text(2));
  const auto status = export_status_from_name(row.column_text(5));
  if (!format || !condition || !status) {
    throw FormatError("catalog " + db.name() + ": export '" + x.uid + "' has unknown format '" +
                      row.column_text(1) + "', condition '" + row.column_text(2) + "' or status '" +
                      row.column_text(5) + "'");
  }
  x.format = *format;
  x.condition = *condition;
  x.mapping_uid = row.column_text(3);
  x.path = row.column_text(4);
  x.status = *status;
  x.episodes = row.column_int64(6);
  x.frames = row.column_int64(7);
  x.bytes = row.column_int64(8);
  x.options_json = row.column_text(9);
  x.manifest_sha256 = row.column_text(10);
  x.started_ns = row.column_int64(11);
  x.finished_ns = row.column_optional_int64(12);
  x.notes = row.column_text(13);
  return x;
}

std::optional<DatasetExportRecord> find_export(Database& db, std::string_view uid) {
  Statement query(db,
                  std::string("SELECT ") + kExportColumns + " FROM dataset_exports WHERE uid = ?");
  query.bind_text(1, uid);
  if (!query.step()) return std::nullopt;
  return read_export(db, query);
}

DatasetExportRecord require_export(Database& db, std::string_view uid) {
  auto x = find_export(db, uid);
  if (!x) {
    throw ConfigError("catalog " + db.name() + " has no export with uid '" + std::string(uid) +
                      "'");
  }
  return *std::move(x);
}

void require_writing(const DatasetExportRecord& x, std::string_view action) {
  if (x.status == ExportStatus::Writing) return;
  throw ConfigError("cannot " + std::string(action) + " export '" + x.uid + "': it is " +
                    std::string(export_status_name(x.status)) + ", not writing");
}

// Absolute, or relative to the data root without leaving it: the browser
// resolves a relative path against the root it opened the catalog in.
void check_dataset_path(std::string_view uid, std::string_view path) {
  const std::string who = "export '" + std::string(uid) + "': ";
  if (path.empty()) throw ConfigError(who + "the dataset path is empty");
  const std::filesystem::path p(path);
  if (p.is_absolute()) return;
  const auto normal = p.lexically_normal();
  bool escapes = p.has_root_name() || normal.empty() || normal == ".";
  for (const auto& part : normal) escapes = escapes || part == "..";
  if (escapes) {
    throw ConfigError(who + "dataset path '" + std::string(path) +
                      "' must be absolute, or relative to the data root and inside it");
  }
}

void check_sha256(std::string_view uid, std::string_view digest) {
  if (digest.empty()) return;
  bool ok = digest.size() == 64;
  for (const char c : digest) ok = ok && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
  if (!ok) {
    throw ConfigError("export '" + std::string(uid) + "': manifest digest '" + std::string(digest) +
                      "' is not a SHA-256 (64 lowercase hex digits)");
  }
}

void check_count(std::string_view uid, std::string_view what, std::int64_t value) {
  if (value < 0) {
    throw ConfigError("export '" + std::string(uid) + "': " + std::string(what) + " " +
                      std::to_string(value) + " is negative");
  }
}

}  // namespace

void Catalog::begin_export(const DatasetExportRecord& dataset_export) {
  auto& db = impl_->db;
  const DatasetExportRecord& x = dataset_export;
  check_uid("export uid", x.uid);
  const std::string who = "export '" + x.uid + "': ";
  // The enums come from callers as plain values; a cast int has no name.
  if (export_format_name(x.format).empty()) {
    throw ConfigError(who + "unknown format " + std::to_string(static_cast<int>(x.format)) +
                      "; valid formats: lerobot, act, robomimic, zarr");
  }
  if (export_condition_name(x.condition).empty()) {
    throw ConfigError(who + "unknown condition " + std::to_string(static_cast<int>(x.condition)) +
                      "; valid conditions: T, P-, P+");
  }
  const std::string condition(export_condition_name(x.condition));
  if (x.condition == ExportCondition::T && !x.mapping_uid.empty()) {
    throw ConfigError(who + "condition T uses no mapping, but mapping '" + x.mapping_uid +
                      "' was given");
  }
  if (x.condition != ExportCondition::T && x.mapping_uid.empty()) {
    throw ConfigError(who + "condition " + condition + " needs the mapping it was built through");
  }
  check_dataset_path(x.uid, x.path);
  Transaction tx(db);
  if (find_export(db, x.uid)) throw ConfigError(who + "is already in the catalog");
  if (!x.mapping_uid.empty()) {
    Statement mapping(db, "SELECT 1 FROM mapping_models WHERE uid = ?");
    mapping.bind_text(1, x.mapping_uid);
    if (!mapping.step()) {
      throw ConfigError(who + "no mapping '" + x.mapping_uid + "' in catalog " + db.name() +
                        " (condition " + condition + ")");
    }
  }
  Statement insert(db, std::string("INSERT INTO dataset_exports (") + kExportColumns +
                           ") VALUES (?, ?, ?, ?, ?, ?, 0, 0, 0, ?, NULL, ?, NULL, ?)");
  insert.bind_text(1, x.uid)
      .bind_text(2, export_format_name(x.format))
      .bind_text(3, condition)
      .bind_text_or_null(4, x.mapping_uid)
      .bind_text(5, x.path)
      .bind_text(6, export_status_name(ExportStatus::Writing))
      .bind_text(7, x.options_json.empty() ? "{}" : x.options_json)
      .bind_int64(8, x.started_ns != 0 ? x.started_ns : realtime_now_ns())
      .bind_text(9, x.notes)
      .run();
  tx.commit();
}

void Catalog::add_exported_episode(const std::string& export_uid, const std::string& episode_uid,
                                   std::int64_t dataset_episode_index, std::int64_t frames) {
  auto& db = impl_->db;
  check_count(export_uid, "dataset episode index", dataset_episode_index);
  check_count(export_uid, "frame count of episode '" + episode_uid + "'", frames);
  Transaction tx(db);
  require_writing(require_export(db, export_uid), "add episodes to");
  require_episode(db, episode_uid);
  Statement taken(db,
                  "SELECT episode_uid, dataset_episode_index FROM dataset_export_episodes "
                  "WHERE export_uid = ? AND (episode_uid = ? OR dataset_episode_index = ?)");
  taken.bind_text(1, export_uid).bind_text(2, episode_uid).bind_int64(3, dataset_episode_index);
  if (taken.step()) {
    const std::string other = taken.column_text(0);
    if (other == episode_uid) {
      throw ConfigError("episode '" + episode_uid + "' is already in export '" + export_uid +
                        "' as its episode " + std::to_string(taken.column_int64(1)));
    }
    throw ConfigError("export '" + export_uid + "' already has episode '" + other +
                      "' at dataset index " + std::to_string(dataset_episode_index));
  }
  Statement insert(db,
                   "INSERT INTO dataset_export_episodes "
                   "(export_uid, episode_uid, dataset_episode_index, frames) VALUES (?, ?, ?, ?)");
  insert.bind_text(1, export_uid)
      .bind_text(2, episode_uid)
      .bind_int64(3, dataset_episode_index)
      .bind_int64(4, frames)
      .run();
  tx.commit();
}

void Catalog::finish_export(const std::string& uid, ExportStatus status, std::int64_t episodes,
                            std::int64_t frames, std::int64_t bytes,
                            const std::string& manifest_sha256, TimeNs finished_ns) {
  auto& db = impl_->db;
  if (status != ExportStatus::Complete && status != ExportStatus::Failed &&
      status != ExportStatus::Cancelled) {
    throw ConfigError("export '" + uid +
                      "' can only finish as complete, failed or cancelled, not as '" +
                      std::string(export_status_name(status)) + "'");
  }
  check_count(uid, "episode count", episodes);
  check_count(uid, "frame count", frames);
  check_count(uid, "byte count", bytes);
  check_sha256(uid, manifest_sha256);
  Transaction tx(db);
  const DatasetExportRecord x = require_export(db, uid);
  require_writing(x, "finish");
  if (finished_ns < x.started_ns) {
    throw ConfigError("export '" + uid + "': finished at " + std::to_string(finished_ns) +
                      " ns, before it started at " + std::to_string(x.started_ns) + " ns");
  }
  Statement update(db,
                   "UPDATE dataset_exports SET status = ?, episodes = ?, frames = ?, bytes = ?, "
                   "manifest_sha256 = ?, finished_ns = ? WHERE uid = ?");
  update.bind_text(1, export_status_name(status))
      .bind_int64(2, episodes)
      .bind_int64(3, frames)
      .bind_int64(4, bytes)
      .bind_text_or_null(5, manifest_sha256)
      .bind_int64(6, finished_ns)
      .bind_text(7, uid)
      .run();
  tx.commit();
}

std::optional<DatasetExportRecord> Catalog::get_export(const std::string& uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  return find_export(db, uid);
}

std::vector<DatasetExportRecord> Catalog::exports(std::optional<ExportFormat> format) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  Statement query(db, std::string("SELECT ") + kExportColumns + " FROM dataset_exports" +
                          (format ? " WHERE format = ?" : "") +
                          " ORDER BY started_ns DESC, uid DESC");
  // An out-of-range format binds "" and so matches nothing.
  if (format) query.bind_text(1, export_format_name(*format));
  std::vector<DatasetExportRecord> out;
  while (query.step()) out.push_back(read_export(db, query));
  return out;
}

std::vector<EpisodeExport> Catalog::exports_of_episode(const std::string& episode_uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_episode(db, episode_uid);
  // The subquery renames its columns, so kExportColumns stay unambiguous.
  Statement query(db, std::string("SELECT ") + kExportColumns +
                          ", e.dataset_index, e.episode_frames FROM dataset_exports JOIN "
                          "(SELECT export_uid, dataset_episode_index AS dataset_index, "
                          "frames AS episode_frames FROM dataset_export_episodes "
                          "WHERE episode_uid = ?) e ON e.export_uid = uid "
                          "ORDER BY started_ns DESC, uid DESC");
  query.bind_text(1, episode_uid);
  std::vector<EpisodeExport> out;
  while (query.step()) {
    EpisodeExport row;
    row.dataset = read_export(db, query);
    row.entry = {row.dataset.uid, episode_uid, query.column_int64(14), query.column_int64(15)};
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<ExportedEpisode> Catalog::exported_episodes(const std::string& export_uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_export(db, export_uid);
  Statement query(db,
                  "SELECT export_uid, episode_uid, dataset_episode_index, frames "
                  "FROM dataset_export_episodes WHERE export_uid = ? "
                  "ORDER BY dataset_episode_index");
  query.bind_text(1, export_uid);
  std::vector<ExportedEpisode> out;
  while (query.step()) {
    out.push_back(
        {query.column_text(0), query.column_text(1), query.column_int64(2), query.column_int64(3)});
  }
  return out;
}

}  // namespace seedumi
