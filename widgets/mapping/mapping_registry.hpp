#pragma once
// Which fitted mappings a data root holds and which one each rig drives its
// robot with. The wizard and the Mapping panel see only this interface; the
// studio's implementation is the catalog's mapping_models table
// (catalog_mapping_registry.hpp), shared with `seedumi mapping`. The fields
// mirror the catalog's MappingRecord.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/catalog/catalog_types.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

enum class MappingState : std::uint8_t { Candidate = 0, Active, Retired, Rejected };
// "candidate", "active", "retired", "rejected" (the catalog's words).
std::string_view mapping_state_name(MappingState state);
std::optional<MappingState> mapping_state_from_name(std::string_view name);

struct MappingEntry {
  std::string uid;               // the artifact folder's name, e.g. map-20261212-045012-3fa2
  std::string rig;               // e.g. "sim"
  std::string kind = "p_plus";   // which of the wizard's mappings the artifact holds
  std::filesystem::path folder;  // the artifact folder (model.pt + metadata.json)
  MappingState state = MappingState::Candidate;
  // The held-out verdict (core/calibration/mapping_verdict.hpp): a Failed model is only ever
  // added as Rejected, and never activated.
  MappingValidation validation = MappingValidation::Passed;
  std::string metrics_json = "{}";  // the evaluation that judged it (the wizard's report)
  std::string parent_uid;           // the mapping it was fine-tuned from (empty: none)
  std::string notes;
  TimeNs created_ns = 0;  // wall clock, ns since the Unix epoch
  std::optional<TimeNs> activated_ns;
};

class MappingRegistry {
 public:
  virtual ~MappingRegistry() = default;
  // Adds a model as a candidate or a rejected one (entry.state). ConfigError for a duplicate
  // uid, an empty rig or an Active / Retired state (those come only from activate()).
  virtual void add(const MappingEntry& entry) = 0;
  // Makes uid the rig's active mapping and retires the previous active one. An unknown uid is
  // registered first from folder and metrics_json; a known one must belong to the rig and not
  // be rejected (ConfigError otherwise).
  virtual void activate(const std::string& rig, const std::string& uid,
                        const std::filesystem::path& folder, const std::string& metrics_json) = 0;
  // candidate -> rejected. ConfigError for an unknown uid or one that is not a candidate.
  virtual void reject(const std::string& uid) = 0;
  virtual std::optional<MappingEntry> find(const std::string& uid) const = 0;
  virtual std::optional<MappingEntry> active(const std::string& rig) const = 0;
  // Newest first; an empty rig lists every rig's.
  virtual std::vector<MappingEntry> models(const std::string& rig = {}) const = 0;
};

}  // namespace seedumi
