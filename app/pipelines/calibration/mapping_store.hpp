#pragma once
// The one writer of mapping artifacts, for `calibrate all`, the staged commands and the studio's
// wizard alike: <data>/mappings/<uid>/ holds model.pt + metadata.json (learn::save_artifact),
// polynomial.json (the per-joint baseline of the mapping's family) and report.json (provenance
// and the figures that judged it, kMappingProvenanceKeys at its top level), and the catalog's
// mapping table gets its row. The files go first, so a row never points at nothing; a failure
// while writing removes the folder.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/catalog/catalog.hpp"
#include "core/learn/artifact_regressor.hpp"
#include "core/learn/mapping_model.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

inline constexpr const char* kPolynomialFileName = "polynomial.json";
inline constexpr const char* kReportFileName = "report.json";

// Who made a mapping; report.json's "made_by".
enum class MappingOrigin : std::uint8_t { CalibrateAll = 1, StageFit, StageFinetune, StudioWizard };
// "calibrate all", "calibrate fit", "calibrate finetune", "studio wizard".
std::string_view origin_name(MappingOrigin origin);

// The top-level keys of every report.json, whoever wrote it.
inline constexpr std::array<std::string_view, 15> kMappingProvenanceKeys{"uid",
                                                                         "rig",
                                                                         "kind",
                                                                         "parent_uid",
                                                                         "created_utc",
                                                                         "made_by",
                                                                         "studio_version",
                                                                         "git_revision",
                                                                         "validation",
                                                                         "notes",
                                                                         "history_length_k",
                                                                         "training_episodes",
                                                                         "options",
                                                                         "metrics",
                                                                         "report"};

// The artifact metadata every mapping of this hand carries: the Wuji joint order, K and the
// standard history input layout; training episodes and metrics are the caller's.
learn::ArtifactMetadata mapping_metadata(std::size_t history_length_k,
                                         std::vector<std::string> training_episodes = {},
                                         HistoryMemory memory = HistoryMemory::Off);

struct MappingToStore {
  std::string rig = "sim";
  std::string kind;        // "p_minus", "p_plus"
  std::string parent_uid;  // fine-tuned from (empty: none)
  MappingOrigin origin = MappingOrigin::CalibrateAll;
  MappingValidation validation = MappingValidation::Passed;
  std::string notes;
  nlohmann::json metrics = nlohmann::json::object();  // the row's metrics_json
  nlohmann::json options = nlohmann::json::object();  // what shaped the run
  const learn::MlpRegressor* model = nullptr;
  learn::ArtifactMetadata metadata;                  // training_episodes become provenance too
  const PolynomialBaseline* polynomial = nullptr;    // required: the family's baseline
  nlohmann::json report = nlohmann::json::object();  // the stage's own report
};

// Writes the folder under a new uid and registers the row (a candidate, or rejected when the
// validation failed). ConfigError for a missing model or polynomial, IoError when the files
// cannot be written, ConfigError from the catalog.
MappingRecord store_mapping(const DataRoot& root, Catalog& catalog, const MappingToStore& m);

// A finished calibration report's P+ (with its polynomial and the whole report), judged by
// judge_report and stored by store_mapping: what `calibrate all --save` and the wizard's
// Accept both do. ConfigError when the report has no P+ or no evaluation yet.
struct StoredCalibration {
  MappingRecord record;
  std::filesystem::path folder;
  MappingVerdict verdict;
};
StoredCalibration store_calibration(const DataRoot& root, Catalog& catalog, const std::string& rig,
                                    const CalibrationReport& report, CalibrationScale scale,
                                    MappingOrigin origin);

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
// The history memory of a stored artifact, from its metadata.json's input_layout (FormatError
// when unreadable, ConfigError for a layout this build does not know).
HistoryMemory stored_history_memory(const std::filesystem::path& folder);

}  // namespace seedumi
