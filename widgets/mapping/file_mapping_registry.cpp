#include "widgets/mapping/file_mapping_registry.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <system_error>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr std::array<std::pair<MappingState, std::string_view>, 4> kStateNames{{
    {MappingState::Candidate, "candidate"},
    {MappingState::Active, "active"},
    {MappingState::Retired, "retired"},
    {MappingState::Rejected, "rejected"},
}};

// Artifact folders inside the registry's folder are stored relative to it, so a data root
// can be moved or copied as a whole.
std::string stored_folder(const std::filesystem::path& folder, const std::filesystem::path& base) {
  const auto rel = folder.lexically_normal().lexically_relative(base.lexically_normal());
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return folder.generic_string();
}

}  // namespace

std::string_view mapping_state_name(MappingState state) {
  for (const auto& [s, name] : kStateNames)
    if (s == state) return name;
  return "unknown";
}

std::optional<MappingState> mapping_state_from_name(std::string_view name) {
  for (const auto& [s, n] : kStateNames)
    if (n == name) return s;
  return std::nullopt;
}

nlohmann::json to_json(const MappingEntry& e) {
  nlohmann::json j{{"uid", e.uid},
                   {"rig", e.rig},
                   {"kind", e.kind},
                   {"folder", e.folder.generic_string()},
                   {"status", std::string(mapping_state_name(e.state))},
                   {"created_ns", e.created_ns},
                   {"parent_uid", e.parent_uid},
                   {"notes", e.notes}};
  // Kept as JSON, not as a string, so the file reads well.
  j["metrics"] = nlohmann::json::parse(e.metrics_json, nullptr, false);
  if (j["metrics"].is_discarded()) j["metrics"] = e.metrics_json;
  if (e.activated_ns) j["activated_ns"] = *e.activated_ns;
  return j;
}

MappingEntry mapping_entry_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw FormatError("mapping registry: a model entry is not an object");
  auto text = [&](const char* key, bool required) -> std::string {
    if (!j.contains(key)) {
      if (required) throw FormatError(std::string("mapping registry: a model lacks '") + key + "'");
      return {};
    }
    if (!j[key].is_string())
      throw FormatError(std::string("mapping registry: '") + key + "' is not a string");
    return j[key].get<std::string>();
  };
  MappingEntry e;
  e.uid = text("uid", true);
  e.rig = text("rig", true);
  e.kind = text("kind", false);
  e.folder = text("folder", true);
  const std::string status = text("status", true);
  const auto state = mapping_state_from_name(status);
  if (!state)
    throw FormatError("mapping registry: model " + e.uid + " has an unknown status '" + status +
                      "'");
  e.state = *state;
  e.parent_uid = text("parent_uid", false);
  e.notes = text("notes", false);
  if (j.contains("created_ns") && j["created_ns"].is_number_integer())
    e.created_ns = j["created_ns"].get<TimeNs>();
  if (j.contains("activated_ns") && j["activated_ns"].is_number_integer())
    e.activated_ns = j["activated_ns"].get<TimeNs>();
  if (j.contains("metrics"))
    e.metrics_json =
        j["metrics"].is_string() ? j["metrics"].get<std::string>() : j["metrics"].dump();
  return e;
}

FileMappingRegistry::FileMappingRegistry(std::filesystem::path file) : file_(std::move(file)) {
  std::error_code ec;
  if (!std::filesystem::exists(file_, ec)) return;
  std::ifstream in(file_);
  if (!in) throw IoError("mapping registry: cannot read " + file_.string());
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("models") || !j["models"].is_array())
    throw FormatError("mapping registry: " + file_.string() +
                      " is not a registry (no 'models' list)");
  if (j.value("version", 0) > kFormatVersion)
    throw FormatError("mapping registry: " + file_.string() + " is version " +
                      std::to_string(j.value("version", 0)) + ", newer than this studio reads (" +
                      std::to_string(kFormatVersion) + ")");
  const auto base = file_.parent_path();
  try {
    for (const auto& m : j["models"]) {
      MappingEntry e = mapping_entry_from_json(m);
      if (e.folder.is_relative()) e.folder = base / e.folder;
      entries_.push_back(std::move(e));
    }
  } catch (const FormatError& e) {
    throw FormatError(std::string(e.what()) + " (in " + file_.string() + ")");
  }
}

std::filesystem::path FileMappingRegistry::default_file(const std::filesystem::path& data_root) {
  return data_root / "mappings" / "registry.json";
}

MappingEntry* FileMappingRegistry::lookup(const std::string& uid) {
  for (auto& e : entries_)
    if (e.uid == uid) return &e;
  return nullptr;
}

void FileMappingRegistry::add(const MappingEntry& entry) {
  if (entry.uid.empty()) throw ConfigError("mapping registry: a model needs a uid");
  if (entry.rig.empty()) throw ConfigError("mapping registry: model " + entry.uid + " has no rig");
  if (lookup(entry.uid) != nullptr)
    throw ConfigError("mapping registry: model " + entry.uid + " is already registered");
  if (entry.state != MappingState::Candidate && entry.state != MappingState::Rejected)
    throw ConfigError("mapping registry: model " + entry.uid +
                      " must be added as a candidate or "
                      "rejected, not " +
                      std::string(mapping_state_name(entry.state)));
  entries_.push_back(entry);
  if (entries_.back().created_ns == 0) entries_.back().created_ns = realtime_now_ns();
  save();
}

void FileMappingRegistry::activate(const std::string& rig, const std::string& uid,
                                   const std::filesystem::path& folder,
                                   const std::string& metrics_json) {
  if (rig.empty()) throw ConfigError("mapping registry: activating " + uid + " needs a rig");
  const std::vector<MappingEntry> before = entries_;
  MappingEntry* target = lookup(uid);
  if (target == nullptr) {
    MappingEntry e;
    e.uid = uid;
    e.rig = rig;
    e.folder = folder;
    e.metrics_json = metrics_json.empty() ? "{}" : metrics_json;
    e.created_ns = realtime_now_ns();
    if (uid.empty()) throw ConfigError("mapping registry: a model needs a uid");
    entries_.push_back(std::move(e));
    target = &entries_.back();
  } else if (target->rig != rig) {
    throw ConfigError("mapping registry: model " + uid + " belongs to rig '" + target->rig +
                      "', not '" + rig + "'");
  } else if (target->state == MappingState::Rejected) {
    throw ConfigError("mapping registry: model " + uid + " was rejected and cannot be activated");
  }
  if (target->state == MappingState::Active) return;
  for (auto& e : entries_)
    if (e.rig == rig && e.state == MappingState::Active) e.state = MappingState::Retired;
  target->state = MappingState::Active;
  target->activated_ns = realtime_now_ns();
  try {
    save();
  } catch (...) {
    entries_ = before;  // the file still says what it said
    throw;
  }
}

void FileMappingRegistry::reject(const std::string& uid) {
  MappingEntry* e = lookup(uid);
  if (e == nullptr) throw ConfigError("mapping registry: no model " + uid);
  if (e->state != MappingState::Candidate)
    throw ConfigError("mapping registry: model " + uid + " is " +
                      std::string(mapping_state_name(e->state)) + "; only a candidate is rejected");
  e->state = MappingState::Rejected;
  try {
    save();
  } catch (...) {
    e->state = MappingState::Candidate;
    throw;
  }
}

std::optional<MappingEntry> FileMappingRegistry::find(const std::string& uid) const {
  for (const auto& e : entries_)
    if (e.uid == uid) return e;
  return std::nullopt;
}

std::optional<MappingEntry> FileMappingRegistry::active(const std::string& rig) const {
  for (const auto& e : entries_)
    if (e.rig == rig && e.state == MappingState::Active) return e;
  return std::nullopt;
}

std::vector<MappingEntry> FileMappingRegistry::models(const std::string& rig) const {
  std::vector<MappingEntry> out;
  for (const auto& e : entries_)
    if (rig.empty() || e.rig == rig) out.push_back(e);
  // Newest first; the order added breaks ties (two models within one clock tick).
  std::stable_sort(out.begin(), out.end(), [](const MappingEntry& a, const MappingEntry& b) {
    return a.created_ns > b.created_ns;
  });
  return out;
}

void FileMappingRegistry::save() const {
  nlohmann::json models = nlohmann::json::array();
  std::map<std::string, std::string> active_per_rig;
  const auto base = file_.parent_path();
  for (const auto& e : entries_) {
    nlohmann::json j = to_json(e);
    j["folder"] = stored_folder(e.folder, base);
    models.push_back(std::move(j));
    if (e.state == MappingState::Active) active_per_rig[e.rig] = e.uid;
  }
  const nlohmann::json doc{
      {"version", kFormatVersion}, {"active", active_per_rig}, {"models", std::move(models)}};
  std::error_code ec;
  std::filesystem::create_directories(base, ec);
  if (ec) throw IoError("mapping registry: cannot create " + base.string() + ": " + ec.message());
  const auto tmp = std::filesystem::path(file_.string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << doc.dump(2) << "\n";
    out.flush();
    if (!out) throw IoError("mapping registry: cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file_, ec);
  if (ec) throw IoError("mapping registry: cannot replace " + file_.string() + ": " + ec.message());
}

}  // namespace seedumi
