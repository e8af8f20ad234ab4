#pragma once
// What the Evaluation panel drives: evaluation campaigns (core/eval, app/pipelines/eval) behind
// a narrow interface of core types. The studio's implementation (app/studio/studio_eval_backend)
// runs a campaign on a worker thread; tests use a fake paced by the test.
//
// Thread rule: every call and every callback on the GUI thread. start() returns at once; changed
// and finished follow later, never from inside the call.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/eval/campaign_state.hpp"

namespace seedumi {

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
  // report.md, report.csv and report.png of the campaign into `dir`; returns the PNG's path.
  // Throws seedumi::Error naming what could not be written.
  virtual std::filesystem::path write_report(const std::string& name,
                                             const std::filesystem::path& dir) = 0;
};

}  // namespace seedumi
