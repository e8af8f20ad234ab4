#pragma once
// What the Evaluation panel drives: evaluation campaigns (core/eval, app/pipelines/eval) behind
// a narrow interface of core types. The studio's implementation (app/studio/studio_eval_backend)
// runs a campaign on a worker thread; tests use a fake paced by the test.
//
// Thread rule: every call and every callback on the GUI thread. start() returns at once; changed
// and finished follow later, never from inside the call.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/eval/campaign_state.hpp"

namespace seedumi {

// Operator-paced runs on the studio's live rig (docs/EVALUATION.md, "On the robot"): what the
// panel shows the operator, and the operator's answers.
struct OperatorPrompt {
  enum class Step : std::uint8_t { None = 0, AwaitStart, Running, AwaitLabel };
  Step step = Step::None;
  std::string cell;  // "task / backbone / condition"
  int rollout = 0;   // 1-based, of `of`
  int of = 0;
  std::string episode_uid;  // AwaitLabel: the rollout to label, and how it ended
  std::string end;
};
enum class OperatorAnswer : std::uint8_t { Start = 0, Stop, Success, Failure, Pause };

// What the definition form offers.
struct EvalChoices {
  std::vector<std::string> tasks;  // the sim tasks a campaign can run ("spray", "ball", ...)
  // Mappings that P- / P+ training data can have gone through: uid and a short label.
  std::vector<std::pair<std::string, std::string>> p_minus_mappings;
  std::vector<std::pair<std::string, std::string>> p_plus_mappings;
};

class EvalBackend {
 public:
  using ChangedFn = std::function<void()>;  // a rollout was filed or a cell began
  // Empty message: every cell has its rollouts; else why the run stopped (paused, a cell that
  // could not go on). The campaign stays resumable either way.
  using FinishedFn = std::function<void(const std::string& message)>;
  using PromptFn = std::function<void(const OperatorPrompt& prompt)>;

  virtual ~EvalBackend() = default;
  virtual EvalChoices choices() const = 0;
  // The campaigns the catalog holds, by name.
  virtual std::vector<std::string> campaigns() const = 0;
  // Throws seedumi::Error naming the campaign when the catalog has none of that name.
  virtual CampaignState state(const std::string& name) const = 0;
  // Checks and stores a definition (the campaign JSON of docs/EVALUATION.md); returns its name.
  // Throws seedumi::Error naming the bad field or cell, or a name that holds another definition.
  virtual std::string define(const std::string& campaign_json,
                             const std::filesystem::path& base_dir) = 0;
  // Runs (or resumes) what the campaign is missing. False when a run is going already.
  virtual bool start(const std::string& name, ChangedFn changed, FinishedFn finished) = 0;
  // Ends the rollout in progress safely and stops; resumable.
  virtual void pause() = 0;
  virtual bool busy() const = 0;
  // Operator mode: empty when the studio's live rig can run rollouts, else why not (the panel
  // shows it). start_operator runs the campaign through prompts (each one on the GUI thread);
  // answer() replies to the prompt shown (Stop and Pause also while a rollout runs).
  virtual std::string operator_unavailable() const = 0;
  virtual bool start_operator(const std::string& name, ChangedFn changed, FinishedFn finished,
                              PromptFn prompt) = 0;
  virtual void answer(OperatorAnswer answer) = 0;
  // report.md, report.csv and report.png of the campaign into `dir`; returns the PNG's path.
  // Throws seedumi::Error naming what could not be written.
  virtual std::filesystem::path write_report(const std::string& name,
                                             const std::filesystem::path& dir) = 0;
};

}  // namespace seedumi
