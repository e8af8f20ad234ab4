#pragma once
// The campaign report (paper Table 1): rows are tasks, columns backbone x
// condition; each cell's success k/n over its labelled rollouts, the rate
// and its Wilson 95 % interval; per-task and per-condition means, the P+
// minus P- lift per task and backbone, and every rollout. Unlabelled
// rollouts are counted apart, never as failures.
#include <optional>
#include <string>
#include <vector>

#include "core/eval/campaign_state.hpp"
#include "core/eval/wilson.hpp"

namespace seedumi {

struct CellResult {
  std::string task;
  std::string backbone;
  ExportCondition condition = ExportCondition::T;
  int planned = 0;
  int done = 0;  // counted rollouts
  int successes = 0;
  int failures = 0;
  int unlabelled = 0;
  int labelled() const { return successes + failures; }
  std::optional<double> rate;  // successes / labelled; nullopt: nothing labelled
  RateInterval interval;       // Wilson 95 % over the labelled ones
};

struct ReportMean {
  std::string name;            // the task, or the condition's name
  std::optional<double> rate;  // mean of the cells' rates; nullopt: no cell rated
  int cells = 0;               // cells that have a rate
};

struct ReportLift {
  std::string task;
  std::string backbone;
  std::optional<double> lift;  // rate(P+) - rate(P-); nullopt: either unrated
};

struct RolloutDetail {
  std::string task;
  std::string backbone;
  ExportCondition condition = ExportCondition::T;
  RolloutOutcome outcome;
};

struct EvalReport {
  std::string campaign;
  std::vector<std::string> tasks;
  std::vector<std::string> backbones;
  std::vector<ExportCondition> conditions;
  std::vector<CellResult> cells;  // task-major, then backbone, then condition
  std::vector<ReportMean> task_means;
  std::vector<ReportMean> condition_means;
  std::vector<ReportLift> lifts;  // empty unless the campaign has P- and P+
  std::vector<RolloutDetail> rollouts;
  int planned = 0;
  int done = 0;

  const CellResult& cell(const std::string& task, const std::string& backbone,
                         ExportCondition condition) const;
  // The mean of a condition's cell rates; nullopt when it is not in the campaign or unrated.
  std::optional<double> condition_mean(ExportCondition condition) const;
};

EvalReport build_report(const CampaignState& state);

// report.md: the matrix, the means, the lifts and the rollouts.
std::string report_markdown(const EvalReport& report);
// report.csv: one row per cell.
std::string report_csv(const EvalReport& report);

// "0.850 [0.640, 0.948]", or "-" without a rate.
std::string format_rate(const std::optional<double>& rate, const RateInterval& interval);

}  // namespace seedumi
