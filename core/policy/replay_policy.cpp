#include "core/policy/replay_policy.hpp"

#include <algorithm>
#include <string>

namespace seedumi {

ReplayPolicy::ReplayPolicy(const std::filesystem::path& folder, SamplerConfig config,
                           std::size_t horizon)
    : horizon_(horizon) {
  if (horizon_ == 0) throw ConfigError("replay policy: the chunk horizon must be at least 1");
  width_ = seedumi::action_width(config.sample);
  EpisodeSampler sampler = EpisodeSampler::open(folder, std::move(config));
  actions_.reserve(sampler.sample_count() * width_);
  EpisodeSample s;
  while (sampler.next(s))
    actions_.insert(actions_.end(), s.action.values.begin(), s.action.values.end());
  metadata_.kind = "replay";
  metadata_.policy_id = "replay:" + sampler.uid();
  metadata_.checkpoint_hash = sampler.uid();
  metadata_.backbone = "replay";
  metadata_.action_width = width_;
  metadata_.raw_json = "{\"episode_uid\": \"" + sampler.uid() +
                       "\", \"steps\": " + std::to_string(step_count()) + "}";
}

PolicyReply ReplayPolicy::infer(const PolicyObservation& obs) {
  if (obs.step < 0)
    throw PolicyError(PolicyFailure::BadObservation,
                      "replay policy: step " + std::to_string(obs.step) + " is before the start");
  const std::size_t n = step_count();
  const auto k = static_cast<std::size_t>(obs.step);
  PolicyReply r;
  r.infer_ms = 0.0;
  r.chunk.width = width_;
  const std::size_t first = std::min(k, n - 1);
  r.chunk.horizon = k >= n ? 1 : std::min(horizon_, n - k);
  const auto begin = actions_.begin() + static_cast<std::ptrdiff_t>(first * width_);
  r.chunk.values.assign(begin, begin + static_cast<std::ptrdiff_t>(r.chunk.horizon * width_));
  return r;
}

}  // namespace seedumi
