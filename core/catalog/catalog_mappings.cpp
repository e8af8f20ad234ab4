// Fitted encoder-to-command mappings (schema version 3): which models exist per
// rig, how they were judged, and which one drives the rig now.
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

constexpr const char* kMappingColumns =
    "uid, rig, kind, relative_path, status, validation, metrics_json, parent_uid, notes, "
    "created_ns, activated_ns";

MappingRecord read_mapping(const Statement& row) {
  MappingRecord m;
  m.uid = row.column_text(0);
  m.rig = row.column_text(1);
  m.kind = row.column_text(2);
  m.relative_path = row.column_text(3);
  m.status = mapping_status_from_name(row.column_text(4)).value_or(MappingStatus::Rejected);
  m.validation =
      row.column_text(5) == "passed" ? MappingValidation::Passed : MappingValidation::Failed;
  m.metrics_json = row.column_text(6);
  m.parent_uid = row.column_text(7);
  m.notes = row.column_text(8);
  m.created_ns = row.column_int64(9);
  m.activated_ns = row.column_optional_int64(10);
  return m;
}

std::optional<MappingRecord> find_mapping(Database& db, std::string_view uid) {
  Statement query(db,
                  std::string("SELECT ") + kMappingColumns + " FROM mapping_models WHERE uid = ?");
  query.bind_text(1, uid);
  if (!query.step()) return std::nullopt;
  return read_mapping(query);
}

MappingRecord require_mapping(Database& db, std::string_view uid) {
  auto m = find_mapping(db, uid);
  if (!m) throw ConfigError("no mapping '" + std::string(uid) + "' in the catalog");
  return *m;
}

void set_status(Database& db, std::string_view uid, MappingStatus status) {
  Statement update(db, "UPDATE mapping_models SET status = ? WHERE uid = ?");
  update.bind_text(1, mapping_status_name(status)).bind_text(2, uid).run();
}

}  // namespace

void Catalog::register_mapping(const MappingRecord& mapping) {
  auto& db = impl_->db;
  check_uid("mapping uid", mapping.uid);
  if (mapping.rig.empty()) throw ConfigError("mapping '" + mapping.uid + "': the rig is empty");
  if (mapping.kind.empty()) throw ConfigError("mapping '" + mapping.uid + "': the kind is empty");
  check_relative_path(mapping.uid, mapping.relative_path);
  Transaction tx(db);
  if (find_mapping(db, mapping.uid))
    throw ConfigError("mapping '" + mapping.uid + "' is already in the catalog");
  if (!mapping.parent_uid.empty()) require_mapping(db, mapping.parent_uid);
  // New models start as candidates; one that failed validation is rejected from the start.
  const MappingStatus status = mapping.validation == MappingValidation::Failed
                                   ? MappingStatus::Rejected
                                   : MappingStatus::Candidate;
  Statement insert(db, std::string("INSERT INTO mapping_models (") + kMappingColumns +
                           ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, NULL)");
  insert.bind_text(1, mapping.uid)
      .bind_text(2, mapping.rig)
      .bind_text(3, mapping.kind)
      .bind_text(4, mapping.relative_path)
      .bind_text(5, mapping_status_name(status))
      .bind_text(6, mapping.validation == MappingValidation::Passed ? "passed" : "failed")
      .bind_text(7, mapping.metrics_json.empty() ? "{}" : mapping.metrics_json)
      .bind_text_or_null(8, mapping.parent_uid)
      .bind_text(9, mapping.notes)
      .bind_int64(10, mapping.created_ns != 0 ? mapping.created_ns : realtime_now_ns())
      .run();
  tx.commit();
}

void Catalog::activate_mapping(const std::string& uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  const MappingRecord m = require_mapping(db, uid);
  if (m.validation == MappingValidation::Failed)
    throw ConfigError("mapping '" + uid +
                      "' failed validation and is never activated; fit a new one");
  if (m.status == MappingStatus::Active) return;
  Statement retire(
      db, "UPDATE mapping_models SET status = 'retired' WHERE rig = ? AND status = 'active'");
  retire.bind_text(1, m.rig).run();
  Statement update(db,
                   "UPDATE mapping_models SET status = 'active', activated_ns = ? WHERE uid = ?");
  update.bind_int64(1, realtime_now_ns()).bind_text(2, uid).run();
  tx.commit();
}

void Catalog::retire_mapping(const std::string& uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  const MappingRecord m = require_mapping(db, uid);
  if (m.status == MappingStatus::Active) set_status(db, uid, MappingStatus::Retired);
  tx.commit();
}

void Catalog::reject_mapping(const std::string& uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  const MappingRecord m = require_mapping(db, uid);
  if (m.status == MappingStatus::Active)
    throw ConfigError("mapping '" + uid + "' drives rig '" + m.rig +
                      "'; activate another one (or retire it) before rejecting it");
  set_status(db, uid, MappingStatus::Rejected);
  tx.commit();
}

std::optional<MappingRecord> Catalog::get_mapping(const std::string& uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  return find_mapping(db, uid);
}

std::optional<MappingRecord> Catalog::active_mapping(const std::string& rig) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  Statement query(db, std::string("SELECT ") + kMappingColumns +
                          " FROM mapping_models WHERE rig = ? AND status = 'active'");
  query.bind_text(1, rig);
  if (!query.step()) return std::nullopt;
  return read_mapping(query);
}

std::vector<MappingRecord> Catalog::mappings(const std::string& rig) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  Statement query(db, std::string("SELECT ") + kMappingColumns + " FROM mapping_models" +
                          (rig.empty() ? "" : " WHERE rig = ?") +
                          " ORDER BY created_ns DESC, uid DESC");
  if (!rig.empty()) query.bind_text(1, rig);
  std::vector<MappingRecord> out;
  while (query.step()) out.push_back(read_mapping(query));
  return out;
}

void Catalog::set_episode_mapping(const std::string& episode_uid, const std::string& mapping_uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  require_episode(db, episode_uid);
  require_mapping(db, mapping_uid);
  Statement update(db, "UPDATE episodes SET mapping_uid = ?, updated_ns = ? WHERE uid = ?");
  update.bind_text(1, mapping_uid).bind_int64(2, realtime_now_ns()).bind_text(3, episode_uid).run();
  tx.commit();
}

}  // namespace seedumi
