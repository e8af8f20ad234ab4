#pragma once
// Mapping artifacts in the data root and the catalog, in one place for `calibrate all` and the
// staged commands: <data>/mappings/<uid>/ holds model.pt + metadata.json (learn::save_artifact),
// polynomial.json (the per-joint baseline, when there is one) and report.json (optional), and
// the mapping table gets its row. The files go first, so a row never points at nothing.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/learn/artifact_regressor.hpp"
#include "core/learn/mapping_model.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

inline constexpr const char* kPolynomialFileName = "polynomial.json";
inline constexpr const char* kReportFileName = "report.json";

// The artifact metadata every mapping of this hand carries: the Wuji joint order, K and the
// standard history input layout; training episodes and metrics are the caller's.
learn::ArtifactMetadata mapping_metadata(std::size_t history_length_k,
                                         std::vector<std::string> training_episodes = {});

struct MappingToStore {
  std::string rig = "sim";
  std::string kind;        // "p_minus", "p_plus"
  std::string parent_uid;  // fine-tuned from (empty: none)
  MappingValidation validation = MappingValidation::Passed;
  std::string notes;
  nlohmann::json metrics = nlohmann::json::object();  // the row's metrics_json
  const learn::MlpRegressor* model = nullptr;
  learn::ArtifactMetadata metadata;
  const PolynomialBaseline* polynomial = nullptr;  // written as polynomial.json when given
  std::optional<nlohmann::json> report;            // written as report.json when given
};

// Writes the folder under a new uid and registers the row (a candidate, or rejected when the
// validation failed). IoError when the files cannot be written, ConfigError from the catalog.
MappingRecord store_mapping(const DataRoot& root, Catalog& catalog, const MappingToStore& m);

// A mapping of the catalog's table, resolved: its row and its folder. ConfigError naming the uid
// when it is not in the table or its folder has no artifact.
struct StoredMapping {
  MappingRecord record;
  std::filesystem::path folder;
};
StoredMapping find_stored_mapping(const DataRoot& root, const Catalog& catalog,
                                  const std::string& uid);

// K of a stored artifact, from its metadata.json (FormatError when unreadable).
std::size_t stored_history_length(const std::filesystem::path& folder);

}  // namespace seedumi
