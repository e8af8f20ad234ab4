#pragma once
// Appending to an existing dataset (internal to the export pipeline, docs/EXPORT.md "Appending"):
// the destination's manifest.json is the record of what the dataset holds and how it was made;
// the new episodes must be made the same way, field for field.
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace seedumi::export_detail {

struct AppendTarget {
  nlohmann::json manifest;                      // as read
  std::string manifest_sha256;                  // of manifest.json when read
  std::map<std::string, std::size_t> episodes;  // uid -> dataset episode index
  std::size_t episode_count = 0;                // episodes the dataset holds
  std::vector<std::string> tasks;               // LeRobot: its tasks in task_index order
};

// Reads `dataset`/manifest.json and compares it with `wanted` (the manifest fields of the new
// export: format, condition, mapping {uid, sha256}, options, state_names, action_names).
// ConfigError naming why when the destination is not a folder the studio exported (a .zarr.zip
// file included: a zip's entries cannot be extended in place), its format cannot be appended to,
// or any compared field differs: then every mismatching field is named with both values.
AppendTarget open_append_target(const std::filesystem::path& dataset, const nlohmann::json& wanted);

// The manifest after the append: the new episodes after the old ones, and an entry in "appends"
// (when, studio version, git revision, options, episodes, skipped).
nlohmann::json appended_manifest(const AppendTarget& target, const nlohmann::json& new_episodes,
                                 const nlohmann::json& append_entry);

}  // namespace seedumi::export_detail
