#include "core/eval/campaign_state.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace seedumi {

bool rollout_counts(std::optional<EpisodeStatus> status, std::string_view end) {
  if (status != EpisodeStatus::Complete) return false;
  // Interruptions, not the policy's doing: the rollout is run again.
  return end != "cancelled" && end != "policy stopped" && end != "e-stopped";
}

namespace {
template <typename Pred>
int count_if(const std::vector<RolloutOutcome>& v, Pred pred) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), pred));
}
}  // namespace

int CellState::counted() const {
  return count_if(rollouts, [](const RolloutOutcome& r) { return r.counts; });
}
int CellState::successes() const {
  return count_if(rollouts, [](const RolloutOutcome& r) { return r.counts && r.success == true; });
}
int CellState::failures() const {
  return count_if(rollouts, [](const RolloutOutcome& r) { return r.counts && r.success == false; });
}
int CellState::unlabelled() const {
  return count_if(rollouts, [](const RolloutOutcome& r) { return r.counts && !r.success; });
}
int CellState::missing() const {
  return std::max(0, planned - counted());
}

int CampaignState::planned() const {
  int n = 0;
  for (const auto& c : cells) n += c.planned;
  return n;
}
int CampaignState::counted() const {
  int n = 0;
  for (const auto& c : cells) n += std::min(c.planned, c.counted());
  return n;
}

void register_campaign(Catalog& catalog, const Campaign& campaign) {
  std::vector<EvalCellRecord> cells;
  for (const auto& c : campaign.cells)
    cells.push_back(
        {campaign.name, c.task, c.backbone, c.condition, c.policy, campaign.rollouts_per_cell});
  catalog.register_campaign({campaign.name, campaign_to_json(campaign), 0}, cells);
}

Campaign load_campaign(const Catalog& catalog, const std::string& name) {
  const auto record = catalog.get_campaign(name);
  if (!record) {
    std::string known;
    for (const auto& c : catalog.campaigns()) known += (known.empty() ? "" : ", ") + c.name;
    throw ConfigError("no campaign '" + name + "' in catalog " + catalog.path().string() +
                      (known.empty() ? " (it has none; `seedumi eval run CAMPAIGN.json` adds one)"
                                     : " (it has: " + known + ")"));
  }
  // Stored absolute: no base folder needed.
  return parse_campaign(record->definition_json, "campaign '" + name + "' in the catalog", "/");
}

CampaignState load_campaign_state(const Catalog& catalog, const std::string& name) {
  CampaignState state;
  state.campaign = load_campaign(catalog, name);
  for (const auto& cell : state.campaign.cells)
    state.cells.push_back({cell, state.campaign.rollouts_per_cell, {}});
  for (const auto& r : catalog.campaign_rollouts(name)) {
    const auto it = std::find_if(state.cells.begin(), state.cells.end(), [&](const CellState& c) {
      return c.cell.task == r.task && c.cell.backbone == r.backbone &&
             c.cell.condition == r.condition;
    });
    if (it == state.cells.end()) continue;  // not in the definition (cannot happen via the API)
    RolloutOutcome o;
    o.episode_uid = r.episode_uid;
    o.end = r.end;
    if (const auto e = catalog.get_episode(r.episode_uid)) {
      o.status = e->status;
      o.success = e->success;
      o.started_ns = e->started_ns;
    }
    // Only the first `planned` count: a cell never has more than it planned.
    o.counts = rollout_counts(o.status, o.end) && it->counted() < it->planned;
    it->rollouts.push_back(std::move(o));
  }
  return state;
}

}  // namespace seedumi
