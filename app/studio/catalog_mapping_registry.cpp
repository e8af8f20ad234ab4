#include "app/studio/catalog_mapping_registry.hpp"

#include <utility>

#include "core/errors.hpp"

namespace seedumi {
namespace {

MappingState state_of(MappingStatus status) {
  switch (status) {
    case MappingStatus::Candidate:
      return MappingState::Candidate;
    case MappingStatus::Active:
      return MappingState::Active;
    case MappingStatus::Retired:
      return MappingState::Retired;
    case MappingStatus::Rejected:
      return MappingState::Rejected;
  }
  return MappingState::Rejected;
}

}  // namespace

CatalogMappingRegistry::CatalogMappingRegistry(Catalog& catalog, std::filesystem::path data_root)
    : catalog_(catalog), data_root_(std::move(data_root)) {}

std::string CatalogMappingRegistry::relative(const std::filesystem::path& folder) const {
  const std::filesystem::path rel =
      folder.is_absolute() ? folder.lexically_relative(data_root_) : folder.lexically_normal();
  if (rel.empty() || *rel.begin() == "..")
    throw ConfigError("mapping folder " + folder.string() + " is not inside the data root " +
                      data_root_.string());
  return rel.generic_string();
}

MappingEntry CatalogMappingRegistry::to_entry(const MappingRecord& r) const {
  MappingEntry e;
  e.uid = r.uid;
  e.rig = r.rig;
  e.kind = r.kind;
  e.folder = data_root_ / r.relative_path;
  e.state = state_of(r.status);
  e.metrics_json = r.metrics_json;
  e.parent_uid = r.parent_uid;
  e.notes = r.notes;
  e.validation = r.validation;
  e.created_ns = r.created_ns;
  e.activated_ns = r.activated_ns;
  return e;
}

void CatalogMappingRegistry::add(const MappingEntry& entry) {
  if (entry.state == MappingState::Active || entry.state == MappingState::Retired)
    throw ConfigError("mapping '" + entry.uid + "': a new model is a candidate or rejected; " +
                      "activate it to make it active");
  if (entry.validation == MappingValidation::Failed && entry.state != MappingState::Rejected)
    throw ConfigError("mapping '" + entry.uid + "' failed validation; it can only be stored as " +
                      "rejected");
  MappingRecord r;
  r.uid = entry.uid;
  r.rig = entry.rig;
  r.kind = entry.kind;
  r.relative_path = relative(entry.folder);
  r.validation = entry.validation;
  r.metrics_json = entry.metrics_json;
  r.parent_uid = entry.parent_uid;
  r.notes = entry.notes;
  r.created_ns = entry.created_ns;
  catalog_.register_mapping(r);  // a failed model is rejected by the catalog itself
  if (entry.state == MappingState::Rejected && entry.validation == MappingValidation::Passed)
    catalog_.reject_mapping(entry.uid);
}

void CatalogMappingRegistry::activate(const std::string& rig, const std::string& uid,
                                      const std::filesystem::path& folder,
                                      const std::string& metrics_json) {
  const auto known = catalog_.get_mapping(uid);
  if (!known) {
    MappingEntry e;
    e.uid = uid;
    e.rig = rig;
    e.folder = folder;
    e.metrics_json = metrics_json;
    add(e);
  } else if (known->rig != rig) {
    throw ConfigError("mapping '" + uid + "' belongs to rig '" + known->rig + "', not '" + rig +
                      "'");
  } else if (known->status == MappingStatus::Rejected) {
    throw ConfigError("mapping '" + uid + "' was rejected; fit a new one instead");
  }
  catalog_.activate_mapping(uid);
}

void CatalogMappingRegistry::reject(const std::string& uid) {
  const auto known = catalog_.get_mapping(uid);
  if (!known) throw ConfigError("no mapping '" + uid + "' in the catalog");
  if (known->status != MappingStatus::Candidate)
    throw ConfigError("mapping '" + uid + "' is " +
                      std::string(mapping_status_name(known->status)) +
                      ", only a candidate can be rejected");
  catalog_.reject_mapping(uid);
}

std::optional<MappingEntry> CatalogMappingRegistry::find(const std::string& uid) const {
  const auto r = catalog_.get_mapping(uid);
  if (!r) return std::nullopt;
  return to_entry(*r);
}

std::optional<MappingEntry> CatalogMappingRegistry::active(const std::string& rig) const {
  const auto r = catalog_.active_mapping(rig);
  if (!r) return std::nullopt;
  return to_entry(*r);
}

std::vector<MappingEntry> CatalogMappingRegistry::models(const std::string& rig) const {
  std::vector<MappingEntry> out;
  for (const auto& r : catalog_.mappings(rig)) out.push_back(to_entry(r));
  return out;
}

}  // namespace seedumi
