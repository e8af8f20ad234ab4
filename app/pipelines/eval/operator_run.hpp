#pragma once
// A campaign run on a live rig, paced by the operator (issue 13: "real robot: the operator
// resets the scene, presses start, labels"): rollout by rollout through an OperatorGate, which
// the CLI (`seedumi eval run FILE --rig RIG`, prompts on the terminal) and the studio's
// Evaluation dock (buttons) implement:
//
//   await_start  "reset the scene for <cell> rollout k of N, then start" -> Start | Pause
//   (the rollout runs: run_live_rollout, app/pipelines/rollout/live_rollout.hpp)
//   await_label  "success or failure?" -> Success | Failure | Pause
//
// The label is filed as the episode's success label in the catalog (the field the sim detector
// and `seedumi label` write; the campaign's success is always the catalog label). The catalog is
// the state, as for the sim: a pause at a prompt, a pause during a rollout (filed cancelled, not
// counted) or a crash leaves the campaign resumable, and the next run first asks for the label
// of every counted rollout that has none, then runs only the missing ones.
#include <atomic>
#include <cstdint>
#include <string>

#include "app/pipelines/eval/eval_run.hpp"
#include "app/pipelines/rollout/live_rollout.hpp"

namespace seedumi {

enum class GateStart : std::uint8_t { Start = 0, Pause };
enum class GateLabel : std::uint8_t { Success = 0, Failure, Pause };

struct StartPrompt {
  const CampaignCell* cell = nullptr;
  int rollout = 0;  // 1-based: the cell's next counted rollout
  int of = 0;       // the cell's planned rollouts
  int done = 0;     // counted rollouts of the campaign
  int planned = 0;
};

struct LabelPrompt {
  const CampaignCell* cell = nullptr;
  std::string episode_uid;
  std::string end;     // how it ended (rollout_end_name)
  std::string reason;  // empty for a resumed rollout
};

// What a gate shares with the rollout in progress: between rollout_started and rollout_ended the
// operator's Stop and Pause set these flags (LiveRolloutControl::stop / pause) instead of
// answering a prompt. Any thread.
class RolloutFlags {
 public:
  void begin() {
    stop_.store(false);
    pause_.store(false);
    running_.store(true);
  }
  void end() { running_.store(false); }
  bool running() const { return running_.load(); }
  // True the first time (so a front end says it once).
  bool request_stop() { return !stop_.exchange(true); }
  bool request_pause() { return !pause_.exchange(true); }
  const std::atomic<bool>& stop() const { return stop_; }
  const std::atomic<bool>& pause() const { return pause_; }

 private:
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> pause_{false};
};

// Called on the run's thread; each call may block until the operator answers.
class OperatorGate {
 public:
  virtual ~OperatorGate() = default;
  virtual GateStart await_start(const StartPrompt& prompt) = 0;
  // Right before the rollout runs (the keys / buttons now stop, pause or e-stop it).
  virtual void rollout_started(const StartPrompt& prompt) = 0;
  // After the rollout is filed (running keys off again).
  virtual void rollout_ended(const RolloutEpisode& episode) = 0;
  virtual GateLabel await_label(const LabelPrompt& prompt) = 0;
};

// Registers the campaign (ConfigError when its name holds another definition) and runs what is
// missing on `rig`, through `gate`. An e-stop (control.estop, at a prompt too) disables the hand
// and ends the run EStopped; a policy that stops or a guard fault ends it CellStopped.
EvalRunResult run_operator_campaign(Catalog& catalog, const Campaign& campaign,
                                    const EvalPolicyFactory& make_policy, LiveRolloutRig& rig,
                                    OperatorGate& gate, const LiveRolloutControl& control,
                                    const EvalRunProgress& progress = {});

}  // namespace seedumi
