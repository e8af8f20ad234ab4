// Appending to an existing dataset (dataset_append.hpp).
#include "app/pipelines/export/dataset_append.hpp"

#include <set>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"
#include "core/storage/sha256.hpp"

namespace seedumi::export_detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestFileName = "manifest.json";

// A json pointer's value, or null where the dataset's manifest lacks it.
json at(const json& j, const char* pointer) {
  const json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p) : json(nullptr);
}

// "fps: 30 in the dataset, 15 given"; for name lists, the first position that differs.
std::string difference(const std::string& field, const json& had, const json& given,
                       bool name_list) {
  if (name_list && had.is_array() && given.is_array()) {
    const std::size_t n = std::min(had.size(), given.size());
    for (std::size_t i = 0; i < n; ++i)
      if (had[i] != given[i])
        return field + ": " + had[i].dump() + " at position " + std::to_string(i) +
               " in the dataset, " + given[i].dump() + " given";
    return field + ": " + std::to_string(had.size()) + " names in the dataset, " +
           std::to_string(given.size()) + " given";
  }
  return field + ": " + had.dump() + " in the dataset, " + given.dump() + " given";
}

}  // namespace

AppendTarget open_append_target(const fs::path& dataset, const json& wanted) {
  const std::string where = "export --append: " + dataset.string();
  std::error_code ec;
  if (!fs::exists(dataset, ec))
    throw ConfigError(where + " does not exist; export without --append to create it");
  if (!fs::is_directory(dataset, ec))
    throw ConfigError(where +
                      " is a file, not a dataset folder; a .zarr.zip store cannot be appended to "
                      "(its entries and central directory would have to be rewritten whole): "
                      "unzip it to a .zarr folder or export a new dataset");
  const fs::path manifest_path = dataset / kManifestFileName;
  if (!fs::exists(manifest_path, ec))
    throw ConfigError(where + " has no " + kManifestFileName +
                      ": it was not exported by the studio, so what it holds cannot be checked");
  AppendTarget t;
  try {
    t.manifest = json::parse(read_small_file(manifest_path));
  } catch (const json::exception& e) {
    throw ConfigError(where + "/" + kManifestFileName + " is not valid JSON: " + e.what());
  }
  t.manifest_sha256 = sha256_of_file(manifest_path);

  const std::string format = at(t.manifest, "/format").is_string()
                                 ? at(t.manifest, "/format").get<std::string>()
                                 : std::string();
  if (format != "lerobot" && format != "zarr")
    throw ConfigError(where + " is a " + (format.empty() ? "dataset of unknown format" : format) +
                      " dataset; appending is supported for lerobot and zarr datasets");

  // Every field that decides what a sample means; all mismatches are named at once.
  const std::pair<std::string, const char*> fields[] = {
      {"format", "/format"},
      {"condition", "/condition"},
      {"mapping uid", "/mapping/uid"},
      {"mapping files sha256", "/mapping/sha256"},
      {"fps", "/options/fps"},
      {"image size", "/options/image_size"},
      {"wrist rotation", "/options/wrist_rotation"},
      {"wrist frame", "/options/wrist_frame"},
      {"wrist in observation", "/options/wrist_in_observation"},
      {"action timing", "/options/action_timing"},
      {"image projection", "/options/image_projection"},
      {"state names (joint order)", "/state_names"},
      {"action names (joint order)", "/action_names"}};
  std::vector<std::string> mismatches;
  for (const auto& [field, pointer] : fields) {
    json had = at(t.manifest, pointer);
    // Manifests written before undistortion existed hold the fisheye as recorded.
    if (had.is_null() && std::string_view(pointer) == "/options/image_projection")
      had = {{"kind", "fisheye"}};
    const json given = at(wanted, pointer);
    const bool name_list = std::string(pointer).ends_with("_names");
    if (had != given) mismatches.push_back(difference(field, had, given, name_list));
  }
  if (!mismatches.empty()) {
    std::string message = where + " was exported differently; nothing was changed:";
    for (const auto& m : mismatches) message += "\n  " + m;
    throw ConfigError(message);
  }
  if (format == "lerobot" && at(t.manifest, "/layout/lerobot_episodes_tasks") != "list<string>")
    throw ConfigError(where +
                      " was written before meta/episodes' tasks column became list<string>; "
                      "appending would mix column types across meta/episodes files, which "
                      "LeRobot cannot load: export it again");

  const json episodes = at(t.manifest, "/episodes");
  if (!episodes.is_array() || episodes.empty())
    throw ConfigError(where + "/" + kManifestFileName + " lists no episodes");
  std::set<std::string> seen_tasks;
  for (const json& e : episodes) {
    const std::string uid = e.value("uid", "");
    const std::size_t index = e.value("dataset_index", t.episode_count);
    if (uid.empty() || index != t.episode_count)
      throw ConfigError(where + "/" + kManifestFileName + ": episode " +
                        std::to_string(t.episode_count) +
                        " has no uid or a dataset_index out of "
                        "order");
    t.episodes.emplace(uid, index);
    ++t.episode_count;
    // The LeRobot writer numbers tasks in the order episodes first use them.
    const std::string task = e.value("task", "");
    if (seen_tasks.insert(task).second) t.tasks.push_back(task);
  }
  return t;
}

json appended_manifest(const AppendTarget& target, const json& new_episodes,
                       const json& append_entry) {
  json m = target.manifest;
  for (const json& e : new_episodes) m["episodes"].push_back(e);
  if (!m.contains("appends") || !m["appends"].is_array()) m["appends"] = json::array();
  m["appends"].push_back(append_entry);
  return m;
}

}  // namespace seedumi::export_detail
