#pragma once
// The honest lower baseline: a recorded episode's actions played open loop.
// The actions are read with EpisodeSampler, the exporter's own sampler, so
// action k is exactly the exported dataset's action k (same options, same
// ticks); the observation is ignored except for its step. At step k the chunk
// is actions k .. k + H - 1 (fewer near the end); past the end it is the last
// action, one row: the hand holds the recorded final posture.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/export/episode_samples.hpp"
#include "core/policy/policy.hpp"

namespace seedumi {

class ReplayPolicy final : public Policy {
 public:
  // What EpisodeSampler::open throws for the folder and config; ConfigError for horizon 0.
  ReplayPolicy(const std::filesystem::path& episode_folder, SamplerConfig config,
               std::size_t horizon);

  const PolicyMetadata& metadata() const override { return metadata_; }
  PolicyReply infer(const PolicyObservation& observation) override;
  void reset() override {}

  std::size_t step_count() const { return actions_.size() / width_; }
  std::size_t action_width() const { return width_; }
  std::span<const double> action(std::size_t k) const {
    return std::span<const double>(actions_).subspan(k * width_, width_);
  }

 private:
  PolicyMetadata metadata_;
  std::size_t horizon_ = 0;
  std::size_t width_ = 0;
  std::vector<double> actions_;  // step_count x width
};

}  // namespace seedumi
