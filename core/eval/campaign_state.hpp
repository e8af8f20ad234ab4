#pragma once
// A campaign's state as the catalog holds it: each cell's filed rollouts with
// their episode's status and success label. The catalog is the truth: a
// rollout's success is its episode's label (the detector's or the operator's
// S/F), never what the run returned.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/eval/campaign.hpp"

namespace seedumi {

struct RolloutOutcome {
  std::string episode_uid;
  std::string end;                      // how the run ended (rollout_end_name)
  std::optional<EpisodeStatus> status;  // the episode's; nullopt: no longer in the catalog
  std::optional<bool> success;          // the episode's label; nullopt: unlabelled
  TimeNs started_ns = 0;
  // Whether it is one of the cell's rollouts: a complete episode that ran to
  // its end. Cancelled, policy-stopped and e-stopped runs, and episodes not
  // complete (recording, recovered after a crash, in the bin), are redone.
  bool counts = false;
};

// The rule behind RolloutOutcome::counts.
bool rollout_counts(std::optional<EpisodeStatus> status, std::string_view end);

struct CellState {
  CampaignCell cell;
  int planned = 0;
  std::vector<RolloutOutcome> rollouts;  // oldest first, counted or not

  int counted() const;
  int successes() const;   // counted and labelled success
  int failures() const;    // counted and labelled failure
  int unlabelled() const;  // counted, no label yet
  int missing() const;     // planned - counted, >= 0
};

struct CampaignState {
  Campaign campaign;
  std::vector<CellState> cells;  // the campaign's order
  int planned() const;
  int counted() const;
};

// Stores the campaign and its cells; the same definition again is a no-op.
// ConfigError when the name holds a different definition.
void register_campaign(Catalog& catalog, const Campaign& campaign);
// ConfigError naming the campaign when the catalog has none of that name
// (listing those it has).
Campaign load_campaign(const Catalog& catalog, const std::string& name);
CampaignState load_campaign_state(const Catalog& catalog, const std::string& name);

}  // namespace seedumi
