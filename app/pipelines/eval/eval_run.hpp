#pragma once
// Runs an evaluation campaign (core/eval) on the sim robot hand, cell by cell:
// each cell's missing rollouts through run_sim_rollouts, every filed episode
// recorded under its cell in the catalog as soon as it is filed. The catalog
// is the state: running the same campaign again resumes it, and a rollout
// that did not count (cancelled, killed, policy stopped) is run again.
// Cancel (Ctrl-C) ends the rollout in progress as the rollout pipeline does
// (the hand holds, the episode is filed as cancelled) and stops; pause is a
// cancel followed by a later run.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "app/pipelines/rollout/policy_factory.hpp"
#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/eval/campaign_state.hpp"

namespace seedumi {

// Builds a cell's policy for the sample options of its dataset (the caller
// knows the policy kinds: servers, TorchScript files, replays).
using EvalPolicyFactory = std::function<std::unique_ptr<Policy>(
    const CampaignCell& cell, const SampleOptions& sample, std::size_t horizon)>;

// The policies of make_policy (ws://, FILE.pt, replay:UID) for the campaign's cells; a replayed
// human demo goes through the mapping of its cell's condition, as that condition's training data
// did. `root` and `catalog` must outlive the factory.
EvalPolicyFactory catalog_policy_factory(const DataRoot& root, const Catalog& catalog,
                                         const Campaign& campaign, PolicyWarning warn = {});

struct EvalRunEvent {
  const CampaignCell* cell = nullptr;
  const RolloutEpisode* episode = nullptr;  // null when a cell starts
  int cell_done = 0;                        // counted rollouts of the cell
  int cell_planned = 0;
  int done = 0;  // counted rollouts of the campaign
  int planned = 0;
};
using EvalRunProgress = std::function<void(const EvalRunEvent&)>;

enum class EvalRunEnd : std::uint8_t {
  Complete = 1,  // every cell has its rollouts
  Cancelled,     // the token: resumable
  CellStopped,   // a cell could not go on (EvalRunResult::reason): resumable once fixed
  Paused,        // operator-paced runs: the operator paused at a prompt or during a rollout
  EStopped,      // operator-paced runs: the e-stop (the hand was disabled)
};
std::string_view eval_run_end_name(EvalRunEnd end);

struct EvalRunResult {
  EvalRunEnd end = EvalRunEnd::Complete;
  std::string reason;  // for CellStopped: the cell and why
  int filed = 0;       // rollout episodes this run filed
  int done = 0;        // counted rollouts of the campaign after the run
  int planned = 0;
};

// The rollout options of a cell: the campaign's duration and execution, the
// condition's mapping, and the dataset's contract when it has a dataset.
// ConfigError when the dataset's condition or mapping is not the cell's.
RolloutOptions cell_rollout_options(const Campaign& campaign, const CampaignCell& cell);

// The cell's state in `state`; ConfigError when the campaign has no such cell.
const CellState& state_of(const CampaignState& state, const CampaignCell& cell);

// Registers the campaign (ConfigError when its name holds another
// definition) and runs what is missing.
EvalRunResult run_campaign(EpisodeStore& store, Catalog& catalog, const Campaign& campaign,
                           const EvalPolicyFactory& make_policy, CancelToken cancel,
                           const EvalRunProgress& progress = {});

}  // namespace seedumi
