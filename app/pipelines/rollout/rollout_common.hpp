#pragma once
// What the sim rollout (sim_rollout.cpp, lockstep) and the live rollout (live_rollout.cpp, the
// wall clock on a running rig) share, so both record the same header, the same chunk timing
// events and the same figures: the guard for policy commands, the policy's JSON for the
// header, one inference record as an event, and the percentile the latency figures use.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/export/sample_contract.hpp"
#include "core/policy/policy.hpp"
#include "core/policy/policy_executor.hpp"
#include "core/safety/command_guard.hpp"

namespace seedumi {

struct RolloutOptions;

// The guard for policy commands at the hand's 1 kHz: one target per tick while a chunk covers
// the step; three missed ticks and the guard holds.
CommandGuardConfig rollout_guard_config();

// The header's `rollout_policy`: what the policy reports and how it is run.
nlohmann::json policy_json(const Policy& policy, const RolloutOptions& options);

// One inference's chunk timing, the text of its Mark event.
std::string inference_record_text(const InferenceRecord& record);

// ConfigError when the policy reports an action width other than the sample options'.
void check_action_width(const Policy& policy, const SampleOptions& sample);

// p in [0, 1]; 0 for no values (nearest rank).
double percentile(std::vector<double> values, double p);

// The catalog note's common part: "(BACKBONE, checkpoint HASH); ended: END (REASON)".
std::string rollout_end_note(const PolicyMetadata& policy, std::string_view end,
                             const std::string& reason);

}  // namespace seedumi
