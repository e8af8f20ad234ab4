#pragma once
// Collection efficiency (the paper's figure: 18 successful demos in 30 min by
// teleoperation vs 52 with SEED-UMI, 2.9x success-normalised), from the
// catalog's episodes.
//
// Methods: human_demo episodes are "SEED-UMI", teleoperation episodes "T".
// Collection time: for each session, the span from its first episode's start
// to its last episode's end (resets and retries between episodes are
// collection time too); an episode outside any session is its own span.
// Only finished episodes (complete or recovered, not in the bin) count.
// Successful demos per 30 min = labelled successes / (time / 1800 s).
// The raw ratio is SEED-UMI's rate over T's; the success-normalised ratio
// multiplies it by (rollout success of P+ / rollout success of T): demos
// that train better policies are worth more, as the paper weighs them.
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

inline constexpr double kEfficiencyWindowS = 1800.0;  // the paper's 30 minutes

struct EfficiencyRow {
  std::string method;         // "SEED-UMI" or "T"
  std::string operator_name;  // empty in the per-method rows
  int sessions = 0;           // spans
  int episodes = 0;
  int successes = 0;
  int unlabelled = 0;
  double collection_s = 0.0;
  std::optional<double> successes_per_window;  // nullopt: no collection time
};

// Rollout success rates of the campaign's P+ and T policies (its condition means).
struct PolicySuccess {
  std::string campaign;
  std::optional<double> p_plus;
  std::optional<double> t;
};

struct EfficiencyReport {
  std::vector<EfficiencyRow> methods;    // SEED-UMI, then T
  std::vector<EfficiencyRow> operators;  // per method, per operator (by name)
  std::optional<double> raw_ratio;       // SEED-UMI / T per 30 min
  std::optional<PolicySuccess> policy;
  std::optional<double> normalised_ratio;  // raw x p_plus / t
  // SEED-UMI's rate x p_plus / t: what the normalised bar draws.
  std::optional<double> normalised_seed_umi_per_window;
};

// `episodes`: any list (other kinds, and demos without a task, such as calibration demos, are
// ignored); `task` empty: every task.
EfficiencyReport compute_efficiency(const std::vector<EpisodeRecord>& episodes,
                                    const std::string& task,
                                    const std::optional<PolicySuccess>& policy);

std::string efficiency_markdown(const EfficiencyReport& report);
std::string efficiency_csv(const EfficiencyReport& report);

}  // namespace seedumi
