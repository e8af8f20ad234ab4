#pragma once
// A fake Evaluation backend for the panel's tests: it keeps campaigns the way the catalog does
// (core's parser checks every definition) and files rollouts, prompts the operator and finishes
// when the test says.
#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "widgets/eval/eval_backend.hpp"

namespace seedumi::test {

class FakeEvalBackend final : public EvalBackend {
 public:
  EvalChoices choices() const override {
    return {{"spray", "ball", "wipe"},
            {{"map-pminus-1", "P\u2212 map-pminus-1"}},
            {{"map-pplus-1", "P+ map-pplus-1"}}};
  }
  std::vector<std::string> campaigns() const override {
    std::vector<std::string> out;
    for (const auto& s : states_) out.push_back(s.campaign.name);
    return out;
  }
  CampaignState state(const std::string& name) const override { return find(name); }
  std::string define(const std::string& json, const std::filesystem::path& base) override {
    last_json = json;
    Campaign c = parse_campaign(json, "the Evaluation panel", base);
    CampaignState s;
    s.campaign = c;
    for (const CampaignCell& cell : c.cells) s.cells.push_back({cell, c.rollouts_per_cell, {}});
    states_.push_back(s);
    return c.name;
  }
  bool start(const std::string& name, ChangedFn changed, FinishedFn finished) override {
    if (busy_) return false;
    running = name;
    changed_ = std::move(changed);
    finished_ = std::move(finished);
    busy_ = true;
    return true;
  }
  void pause() override { pause_asked = true; }
  std::string operator_unavailable() const override { return unavailable; }
  bool start_operator(const std::string& name, ChangedFn changed, FinishedFn finished,
                      PromptFn prompt) override {
    if (!start(name, std::move(changed), std::move(finished))) return false;
    prompt_ = std::move(prompt);
    operator_mode = true;
    return true;
  }
  void answer(OperatorAnswer a) override { answers.push_back(a); }
  bool busy() const override { return busy_; }
  std::filesystem::path write_report(const std::string& name,
                                     const std::filesystem::path& dir) override {
    report_asked = name;
    return dir / "report.png";
  }

  // The test's pace: one rollout filed in cell `index` of the running campaign.
  void file(std::size_t index, std::optional<bool> success, const std::string& end = "completed") {
    CellState& cell = find(running).cells.at(index);
    RolloutOutcome o;
    o.episode_uid = "ep-" + std::to_string(++filed_);
    o.end = end;
    o.status = EpisodeStatus::Complete;
    o.success = success;
    o.counts = rollout_counts(o.status, end);
    cell.rollouts.push_back(o);
    changed_();
  }
  // The run asks the operator (operator mode).
  void prompt(const OperatorPrompt& p) { prompt_(p); }
  void finish(const std::string& message) {
    busy_ = false;
    finished_(message);
  }

  std::string last_json;
  std::string running;
  bool pause_asked = false;
  std::string report_asked;
  std::string unavailable;  // operator_unavailable()
  bool operator_mode = false;
  std::vector<OperatorAnswer> answers;

 private:
  CampaignState& find(const std::string& name) {
    for (auto& s : states_)
      if (s.campaign.name == name) return s;
    throw ConfigError("no campaign '" + name + "'");
  }
  const CampaignState& find(const std::string& name) const {
    return const_cast<FakeEvalBackend*>(this)->find(name);
  }
  std::vector<CampaignState> states_;
  ChangedFn changed_;
  FinishedFn finished_;
  PromptFn prompt_;
  bool busy_ = false;
  int filed_ = 0;
};

}  // namespace seedumi::test
