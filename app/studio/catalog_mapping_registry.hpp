#pragma once
// The MappingRegistry over the catalog's mapping_models table: the studio, the
// CLI (`seedumi mapping`, `seedumi calibrate --activate`) and the paired-replay
// launcher then agree on which model drives each rig.
#include <filesystem>

#include "core/catalog/catalog.hpp"
#include "widgets/mapping/mapping_registry.hpp"

namespace seedumi {

class CatalogMappingRegistry final : public MappingRegistry {
 public:
  // Neither is owned; both must outlive the registry. Folders are stored relative to data_root.
  CatalogMappingRegistry(Catalog& catalog, std::filesystem::path data_root);

  void add(const MappingEntry& entry) override;
  void activate(const std::string& rig, const std::string& uid, const std::filesystem::path& folder,
                const std::string& metrics_json) override;
  void reject(const std::string& uid) override;
  std::optional<MappingEntry> find(const std::string& uid) const override;
  std::optional<MappingEntry> active(const std::string& rig) const override;
  std::vector<MappingEntry> models(const std::string& rig = {}) const override;

 private:
  MappingEntry to_entry(const MappingRecord& record) const;
  std::string relative(const std::filesystem::path& folder) const;

  Catalog& catalog_;
  std::filesystem::path data_root_;
};

}  // namespace seedumi
