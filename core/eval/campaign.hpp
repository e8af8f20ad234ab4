#pragma once
// An evaluation campaign (paper Table 1, docs/EVALUATION.md): every task x
// backbone x condition cell runs rollouts_per_cell rollouts of its own policy.
// Defined by a JSON file; stored in the catalog (schema version 5) as that
// JSON, normalised, so a run can be resumed without the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

struct CampaignCondition {
  ExportCondition condition = ExportCondition::T;
  // The mapping behind the condition's training data: required for P- and
  // P+, empty for T (the dataset_exports rule).
  std::string mapping_uid;
};

struct CampaignExecution {
  std::string mode = "receding";  // "receding" or "ensemble" (RolloutOptions::chunks)
  std::size_t execute_steps = 8;
  double decay = 0.01;
  std::size_t horizon = 16;  // replay policies' chunk length
};

struct CampaignCell {
  std::string task;
  std::string backbone;
  ExportCondition condition = ExportCondition::T;
  std::string policy;   // ws://HOST:PORT, FILE.pt (absolute) or replay:UID
  std::string dataset;  // absolute; its manifest is the policy's contract; may be empty
  std::string prompt;
};

struct Campaign {
  std::string name;
  std::vector<std::string> tasks;
  std::vector<std::string> backbones;
  std::vector<CampaignCondition> conditions;
  int rollouts_per_cell = 20;
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  CampaignExecution execution;
  // One per task x backbone x condition, in that nesting order.
  std::vector<CampaignCell> cells;

  // ConfigError naming the cell when it is not part of the campaign.
  const CampaignCell& cell(std::string_view task, std::string_view backbone,
                           ExportCondition condition) const;
  const CampaignCondition& condition_of(ExportCondition condition) const;
};

// Parses and checks a campaign definition. `source` names it in errors (a
// file name); relative policy and dataset paths are taken against base_dir
// and stored absolute. ConfigError naming the field or cell for anything
// missing, of the wrong type, unknown, duplicated or out of range.
Campaign parse_campaign(std::string_view json_text, const std::string& source,
                        const std::filesystem::path& base_dir);
// The normalised definition (what the catalog stores); parse_campaign reads it back.
std::string campaign_to_json(const Campaign& campaign);

// "task / backbone / condition", for messages and reports.
std::string cell_label(const CampaignCell& cell);

}  // namespace seedumi
