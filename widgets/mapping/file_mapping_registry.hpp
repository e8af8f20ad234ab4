#pragma once
// MappingRegistry over one JSON file, <data root>/mappings/registry.json, until
// the catalog's mapping table takes over. Every change rewrites the file
// through a temporary and a rename, so a crash leaves the old or the new file,
// never half of one. One process at a time (no file locking).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "widgets/mapping/mapping_registry.hpp"

namespace seedumi {

class FileMappingRegistry final : public MappingRegistry {
 public:
  static constexpr int kFormatVersion = 1;
  // Reads the file when it exists (FormatError naming it when it is not a registry);
  // a missing file is an empty registry, written on the first change.
  explicit FileMappingRegistry(std::filesystem::path file);
  // <data_root>/mappings/registry.json
  static std::filesystem::path default_file(const std::filesystem::path& data_root);

  void add(const MappingEntry& entry) override;
  void activate(const std::string& rig, const std::string& uid, const std::filesystem::path& folder,
                const std::string& metrics_json) override;
  void reject(const std::string& uid) override;
  std::optional<MappingEntry> find(const std::string& uid) const override;
  std::optional<MappingEntry> active(const std::string& rig) const override;
  std::vector<MappingEntry> models(const std::string& rig = {}) const override;

  const std::filesystem::path& file() const { return file_; }

 private:
  MappingEntry* lookup(const std::string& uid);
  void save() const;  // IoError naming the file

  std::filesystem::path file_;
  std::vector<MappingEntry> entries_;  // in the order added
};

nlohmann::json to_json(const MappingEntry& entry);
// FormatError naming what is missing or wrong.
MappingEntry mapping_entry_from_json(const nlohmann::json& j);

}  // namespace seedumi
