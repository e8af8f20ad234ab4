#include "app/pipelines/eval/eval_run.hpp"

#include <algorithm>

#include "app/pipelines/rollout/dataset_contract.hpp"
#include "core/errors.hpp"

namespace seedumi {
const CellState& state_of(const CampaignState& s, const CampaignCell& cell) {
  for (const auto& c : s.cells)
    if (c.cell.task == cell.task && c.cell.backbone == cell.backbone &&
        c.cell.condition == cell.condition)
      return c;
  throw ConfigError("campaign " + s.campaign.name + " has no cell " + cell_label(cell));
}

namespace {

struct CellRun {
  int filed = 0;
  int counted = 0;
  bool cancelled = false;
  std::string stopped;  // why the policy stopped, empty: it did not
};

CellRun run_cell_pass(EpisodeStore& store, Catalog& catalog, const Campaign& campaign,
                      const CampaignCell& cell, Policy& policy, RolloutOptions ro,
                      CancelToken cancel, const EvalRunProgress& progress, EvalRunEvent event) {
  CellRun run;
  const RolloutReport report = run_sim_rollouts(
      store, catalog, policy, ro, cancel, nullptr, [&](const RolloutEpisode& e, int, int) {
        // Filed at once: a kill right after loses nothing the catalog has.
        catalog.add_campaign_rollout({campaign.name, cell.task, cell.backbone, cell.condition,
                                      e.uid, std::string(rollout_end_name(e.end)), 0});
        ++run.filed;
        const auto episode = catalog.get_episode(e.uid);
        if (rollout_counts(episode ? std::optional(episode->status) : std::nullopt,
                           rollout_end_name(e.end))) {
          ++run.counted;
          ++event.cell_done;
          ++event.done;
        }
        if (e.end == RolloutEnd::PolicyStopped) run.stopped = e.reason;
        event.episode = &e;
        if (progress) progress(event);
      });
  run.cancelled = report.cancelled;
  return run;
}

}  // namespace

std::string_view eval_run_end_name(EvalRunEnd end) {
  switch (end) {
    case EvalRunEnd::Complete:
      return "complete";
    case EvalRunEnd::Cancelled:
      return "cancelled";
    case EvalRunEnd::CellStopped:
      return "stopped";
    case EvalRunEnd::Paused:
      return "paused";
    case EvalRunEnd::EStopped:
      return "e-stopped";
  }
  return "unknown";
}

RolloutOptions cell_rollout_options(const Campaign& campaign, const CampaignCell& cell) {
  RolloutOptions ro;
  ro.task = cell.task;
  ro.condition = std::string(export_condition_name(cell.condition));
  ro.mapping = campaign.condition_of(cell.condition).mapping_uid;
  ro.prompt = cell.prompt;
  ro.duration_s = campaign.duration_s;
  ro.chunks.mode = campaign.execution.mode == "ensemble" ? ChunkExecution::TemporalEnsemble
                                                         : ChunkExecution::RecedingHorizon;
  ro.chunks.execute_steps = campaign.execution.execute_steps;
  ro.chunks.ensemble_decay = campaign.execution.decay;
  // A sim task's cell runs on its scene, judged by its detector, for the task's length; a
  // campaign's shorter duration_s cuts it (quick checks), a longer one does not stretch it.
  ro.sim_task = rollout_task(ro);
  if (ro.sim_task) ro.sim_task->duration_s = std::min(ro.sim_task->duration_s, campaign.duration_s);
  if (!cell.dataset.empty()) {
    const DatasetContract c = read_dataset_contract(cell.dataset);
    ro.sample = c.sample;
    if (c.condition != ro.condition)
      throw ConfigError("campaign " + campaign.name + " cell " + cell_label(cell) + ": dataset " +
                        cell.dataset + " was exported for condition " + c.condition);
    if (!c.mapping_uid.empty() && c.mapping_uid != ro.mapping)
      throw ConfigError("campaign " + campaign.name + " cell " + cell_label(cell) + ": dataset " +
                        cell.dataset + " went through mapping " + c.mapping_uid +
                        ", the campaign's " + ro.condition + " names " + ro.mapping);
  }
  return ro;
}

EvalRunResult run_campaign(EpisodeStore& store, Catalog& catalog, const Campaign& campaign,
                           const EvalPolicyFactory& make_policy, CancelToken cancel,
                           const EvalRunProgress& progress) {
  register_campaign(catalog, campaign);
  EvalRunResult result;
  for (const auto& cell : campaign.cells) {
    std::unique_ptr<Policy> policy;
    RolloutOptions ro;
    for (;;) {
      const CampaignState state = load_campaign_state(catalog, campaign.name);
      const CellState& cs = state_of(state, cell);
      result.done = state.counted();
      result.planned = state.planned();
      if (cs.missing() == 0) break;
      if (cancel.cancelled()) {
        result.end = EvalRunEnd::Cancelled;
        return result;
      }
      EvalRunEvent event{&cell, nullptr, cs.counted(), cs.planned, result.done, result.planned};
      if (!policy) {
        ro = cell_rollout_options(campaign, cell);
        policy = make_policy(cell, ro.sample, campaign.execution.horizon);
        if (progress) progress(event);
      }
      ro.episodes = cs.missing();
      // Every cell of a task draws the same start poses (rollout k of each backbone and
      // condition starts where the others' rollout k did: a paired comparison); a pass after an
      // attempt that did not count moves on, so no attempt of a cell repeats another's start.
      ro.seed = campaign.seed + cs.rollouts.size();
      const CellRun run =
          run_cell_pass(store, catalog, campaign, cell, *policy, ro, cancel, progress, event);
      result.filed += run.filed;
      if (run.cancelled) {
        result.end = EvalRunEnd::Cancelled;
        result.done = load_campaign_state(catalog, campaign.name).counted();
        return result;
      }
      if (!run.stopped.empty() || run.counted == 0) {
        result.end = EvalRunEnd::CellStopped;
        result.reason = cell_label(cell) + ": " +
                        (run.stopped.empty() ? "no rollout of this pass counted" : run.stopped);
        result.done = load_campaign_state(catalog, campaign.name).counted();
        return result;
      }
    }
  }
  const CampaignState final_state = load_campaign_state(catalog, campaign.name);
  result.done = final_state.counted();
  result.planned = final_state.planned();
  return result;
}

EvalPolicyFactory catalog_policy_factory(const DataRoot& root, const Catalog& catalog,
                                         const Campaign& campaign, PolicyWarning warn) {
  return [&root, &catalog, campaign, warn = std::move(warn)](
             const CampaignCell& cell, const SampleOptions& sample, std::size_t horizon) {
    const std::string mapping = campaign.condition_of(cell.condition).mapping_uid;
    return make_policy({cell.policy, cell.dataset, horizon, mapping}, root, catalog, sample, warn);
  };
}

}  // namespace seedumi
