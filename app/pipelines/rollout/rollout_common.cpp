#include "app/pipelines/rollout/rollout_common.hpp"

#include <algorithm>
#include <cmath>

#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/errors.hpp"

namespace seedumi {

CommandGuardConfig rollout_guard_config() {
  CommandGuardConfig c;
  c.command_period_ns = kNsPerMs;
  c.missed_periods_to_hold = 3;
  return c;
}

nlohmann::json policy_json(const Policy& policy, const RolloutOptions& o) {
  const PolicyMetadata& m = policy.metadata();
  nlohmann::json reported =
      nlohmann::json::parse(m.raw_json.empty() ? "{}" : m.raw_json, nullptr, false);
  return {
      {"kind", m.kind},
      {"policy_id", m.policy_id},
      {"checkpoint_hash", m.checkpoint_hash},
      {"backbone", m.backbone},
      {"condition", o.condition},
      {"mapping", o.mapping},
      {"execution", o.chunks.mode == ChunkExecution::TemporalEnsemble ? "temporal_ensemble"
                                                                      : "receding_horizon"},
      {"ensemble_decay", o.chunks.ensemble_decay},
      {"execute_steps", o.chunks.execute_steps},
      {"fps", o.sample.fps},
      {"image", std::to_string(o.sample.image_width) + "x" + std::to_string(o.sample.image_height)},
      {"reported", reported.is_discarded() ? nlohmann::json(m.raw_json) : reported}};
}

std::string inference_record_text(const InferenceRecord& r) {
  return nlohmann::json{{"chunk_step", r.step},
                        {"sent_s", static_cast<double>(r.sent_ns) * 1e-9},
                        {"received_s", static_cast<double>(r.received_ns) * 1e-9},
                        {"latency_ms", r.latency_ms},
                        {"infer_ms", std::isfinite(r.infer_ms) ? nlohmann::json(r.infer_ms)
                                                               : nlohmann::json(nullptr)},
                        {"horizon", r.horizon},
                        {"first_used_step", r.first_used_step}}
      .dump();
}

void check_action_width(const Policy& policy, const SampleOptions& sample) {
  const std::size_t width = action_width(sample);
  if (policy.metadata().action_width != 0 && policy.metadata().action_width != width)
    throw ConfigError("rollout: the policy's actions are " +
                      std::to_string(policy.metadata().action_width) +
                      " wide, the sample options make them " + std::to_string(width));
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

std::string rollout_end_note(const PolicyMetadata& m, std::string_view end,
                             const std::string& reason) {
  return " (" + m.backbone + ", checkpoint " + m.checkpoint_hash + "); ended: " + std::string(end) +
         (reason.empty() ? std::string() : " (" + reason + ")");
}

}  // namespace seedumi
