#pragma once
// Turning action chunks into one action per policy step, the two ways chunked
// policies are executed:
//
//   TemporalEnsemble (ACT, Zhao et al. 2023, imitate_episodes.py temporal_agg):
//     a chunk is requested at every step; the action at step k is the weighted
//     mean of every chunk's prediction for k, with weights w_i = exp(-m * i),
//     i = 0 for the OLDEST chunk covering k (ACT weighs old predictions most:
//     m = 0.01 there), normalised to sum 1.
//   RecedingHorizon (Diffusion Policy, pi0.5): the action at step k comes from
//     the newest chunk covering k; a new chunk is requested every n steps.
//
// A chunk predicted from the observation of step s covers s .. s + H - 1. When
// inference is slow the chunk arrives at s + d and its first d rows are in the
// past: they are simply never used. A step that no chunk covers has no action
// (nullopt): the caller holds, it never extrapolates. Deterministic, no clock.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "core/policy/policy.hpp"

namespace seedumi {

enum class ChunkExecution : std::uint8_t {
  TemporalEnsemble = 1,
  RecedingHorizon,
};

struct ChunkExecutionConfig {
  ChunkExecution mode = ChunkExecution::RecedingHorizon;
  double ensemble_decay = 0.01;   // m in w_i = exp(-m * i); TemporalEnsemble only
  std::size_t execute_steps = 8;  // n steps of each chunk; RecedingHorizon only
  // ConfigError: decay negative or non-finite, execute_steps 0.
  void validate() const;
};

class ChunkSchedule {
 public:
  explicit ChunkSchedule(ChunkExecutionConfig config);

  // The chunk predicted from step `start_step`'s observation. ConfigError for
  // an empty chunk, a width other than the earlier chunks', or a start before
  // the newest chunk's (replies come back in order).
  void add(std::int64_t start_step, const ActionChunk& chunk);
  // The action for step k, or nullopt when no chunk covers it.
  std::optional<std::vector<double>> action_at(std::int64_t step) const;
  // Whether step k's observation should be sent for inference (given none is in flight).
  bool wants_inference(std::int64_t step) const;
  // Chunks that end before `step` can no longer contribute: drop them.
  void forget_before(std::int64_t step);
  // Records that step k's observation was sent (for the every-n-steps rule).
  void note_request(std::int64_t step) { last_request_step_ = step; }
  void reset();

  const ChunkExecutionConfig& config() const { return config_; }
  std::size_t chunk_count() const { return chunks_.size(); }
  std::optional<std::int64_t> newest_start() const;

 private:
  struct Stored {
    std::int64_t start = 0;
    ActionChunk chunk;
    bool covers(std::int64_t k) const {
      return k >= start && k < start + static_cast<std::int64_t>(chunk.horizon);
    }
  };
  ChunkExecutionConfig config_;
  std::deque<Stored> chunks_;  // by start, oldest first
  std::optional<std::int64_t> last_request_step_;
};

}  // namespace seedumi
