#include "app/pipelines/eval/operator_run.hpp"

namespace seedumi {
namespace {

class OperatorRun {
 public:
  OperatorRun(Catalog& catalog, const Campaign& campaign, const EvalPolicyFactory& make_policy,
              LiveRolloutRig& rig, OperatorGate& gate, const LiveRolloutControl& control,
              const EvalRunProgress& progress)
      : catalog_(catalog),
        campaign_(campaign),
        make_policy_(make_policy),
        rig_(rig),
        gate_(gate),
        control_(control),
        progress_(progress) {}

  EvalRunResult run() {
    register_campaign(catalog_, campaign_);
    for (const auto& cell : campaign_.cells)
      if (!run_cell(cell)) return finish();
    result_.end = EvalRunEnd::Complete;
    return finish();
  }

 private:
  EvalRunResult finish() {
    const CampaignState s = load_campaign_state(catalog_, campaign_.name);
    result_.done = s.counted();
    result_.planned = s.planned();
    return result_;
  }

  bool stop_as(EvalRunEnd end, std::string reason = {}) {
    result_.end = end;
    result_.reason = std::move(reason);
    return false;
  }

  // The e-stop pressed while no rollout runs: the hand is disabled as it would be during one.
  bool estopped() {
    if (!control_.estop || !control_.estop->load()) return false;
    rig_.hand.disable();
    return true;
  }

  // Every counted rollout of the cell without a label gets one first (a pause at the label
  // prompt, a crash, or the rollout just filed). False: the operator paused.
  bool label_missing(const CellState& cs) {
    for (const RolloutOutcome& r : cs.rollouts) {
      if (!r.counts || r.success) continue;
      const std::string reason = r.episode_uid == last_uid_ ? last_reason_ : std::string();
      const GateLabel label = gate_.await_label({&cs.cell, r.episode_uid, r.end, reason});
      if (label == GateLabel::Pause) return false;
      catalog_.set_success(r.episode_uid, label == GateLabel::Success);
    }
    return true;
  }

  bool run_cell(const CampaignCell& cell) {
    std::unique_ptr<Policy> policy;
    RolloutOptions ro;
    for (;;) {
      const CampaignState state = load_campaign_state(catalog_, campaign_.name);
      const CellState& cs = state_of(state, cell);
      const bool labelled = label_missing(cs);
      if (estopped()) return stop_as(EvalRunEnd::EStopped, "e-stop at the prompt");
      if (!labelled) return stop_as(EvalRunEnd::Paused, "at the label prompt");
      if (cs.missing() == 0) return true;
      if (control_.cancel.cancelled()) return stop_as(EvalRunEnd::Cancelled);
      EvalRunEvent event{&cell,      nullptr,         cs.counted(),
                         cs.planned, state.counted(), state.planned()};
      if (!policy) {
        ro = cell_rollout_options(campaign_, cell);
        ro.duration_s = campaign_.duration_s;  // the live rig's scene is the operator's
        policy = make_policy_(cell, ro.sample, campaign_.execution.horizon);
        if (progress_) progress_(event);
      }
      ro.seed = campaign_.seed + cs.rollouts.size();  // recorded: the operator resets the scene
      const StartPrompt prompt{&cell, cs.counted() + 1, cs.planned, state.counted(),
                               state.planned()};
      const GateStart start = gate_.await_start(prompt);
      if (estopped()) return stop_as(EvalRunEnd::EStopped, "e-stop at the prompt");
      if (control_.cancel.cancelled()) return stop_as(EvalRunEnd::Cancelled);
      if (start == GateStart::Pause) return stop_as(EvalRunEnd::Paused, "at the start prompt");
      gate_.rollout_started(prompt);
      const RolloutEpisode e = run_live_rollout(rig_, *policy, ro, control_);
      gate_.rollout_ended(e);
      if (!file(cell, e, event)) return false;
    }
  }

  // Files the rollout under its cell at once (a kill right after loses nothing); false when
  // the run ends with it.
  bool file(const CampaignCell& cell, const RolloutEpisode& e, EvalRunEvent event) {
    catalog_.add_campaign_rollout({campaign_.name, cell.task, cell.backbone, cell.condition, e.uid,
                                   std::string(rollout_end_name(e.end)), 0});
    ++result_.filed;
    last_uid_ = e.uid;
    last_reason_ = e.reason;
    const auto episode = catalog_.get_episode(e.uid);
    if (rollout_counts(episode ? std::optional(episode->status) : std::nullopt,
                       rollout_end_name(e.end))) {
      ++event.cell_done;
      ++event.done;
    }
    event.episode = &e;
    if (progress_) progress_(event);
    switch (e.end) {
      case RolloutEnd::Cancelled:
        return stop_as(control_.cancel.cancelled() ? EvalRunEnd::Cancelled : EvalRunEnd::Paused,
                       e.reason);
      case RolloutEnd::EStopped:
        return stop_as(EvalRunEnd::EStopped, cell_label(cell) + ": " + e.reason);
      case RolloutEnd::PolicyStopped:
      case RolloutEnd::GuardFault:
        return stop_as(EvalRunEnd::CellStopped, cell_label(cell) + ": " + e.reason);
      case RolloutEnd::Completed:
      case RolloutEnd::OperatorStopped:
        return true;
    }
    return true;
  }

  Catalog& catalog_;
  const Campaign& campaign_;
  const EvalPolicyFactory& make_policy_;
  LiveRolloutRig& rig_;
  OperatorGate& gate_;
  const LiveRolloutControl& control_;
  const EvalRunProgress& progress_;
  EvalRunResult result_;
  std::string last_uid_;
  std::string last_reason_;
};

}  // namespace

EvalRunResult run_operator_campaign(Catalog& catalog, const Campaign& campaign,
                                    const EvalPolicyFactory& make_policy, LiveRolloutRig& rig,
                                    OperatorGate& gate, const LiveRolloutControl& control,
                                    const EvalRunProgress& progress) {
  return OperatorRun(catalog, campaign, make_policy, rig, gate, control, progress).run();
}

}  // namespace seedumi
