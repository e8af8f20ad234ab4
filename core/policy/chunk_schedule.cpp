#include "core/policy/chunk_schedule.hpp"

#include <cmath>
#include <string>

namespace seedumi {

void ChunkExecutionConfig::validate() const {
  if (!std::isfinite(ensemble_decay) || ensemble_decay < 0.0)
    throw ConfigError("chunk execution: ensemble decay m " + std::to_string(ensemble_decay) +
                      " must be finite and >= 0");
  if (execute_steps == 0) throw ConfigError("chunk execution: execute_steps must be at least 1");
}

ChunkSchedule::ChunkSchedule(ChunkExecutionConfig config) : config_(config) {
  config_.validate();
}

void ChunkSchedule::add(std::int64_t start_step, const ActionChunk& chunk) {
  if (chunk.horizon == 0 || chunk.width == 0 || chunk.values.size() != chunk.horizon * chunk.width)
    throw ConfigError("action chunk: " + std::to_string(chunk.horizon) + " x " +
                      std::to_string(chunk.width) + " with " + std::to_string(chunk.values.size()) +
                      " values");
  if (!chunks_.empty()) {
    if (chunk.width != chunks_.back().chunk.width)
      throw ConfigError("action chunk: width " + std::to_string(chunk.width) +
                        ", the earlier chunks were " + std::to_string(chunks_.back().chunk.width));
    if (start_step < chunks_.back().start)
      throw ConfigError("action chunk: starts at step " + std::to_string(start_step) +
                        ", before the newest chunk's step " + std::to_string(chunks_.back().start));
  }
  chunks_.push_back({start_step, chunk});
}

std::optional<std::vector<double>> ChunkSchedule::action_at(std::int64_t step) const {
  if (config_.mode == ChunkExecution::RecedingHorizon) {
    for (auto it = chunks_.rbegin(); it != chunks_.rend(); ++it) {
      if (it->start > step) continue;
      // The newest chunk that has started decides; if it has run out, hold (an
      // older chunk's stale plan is not a better answer).
      if (!it->covers(step)) return std::nullopt;
      const auto row = it->chunk.row(static_cast<std::size_t>(step - it->start));
      return std::vector<double>(row.begin(), row.end());
    }
    return std::nullopt;
  }
  std::vector<double> sum;
  double weight_sum = 0.0;
  std::size_t i = 0;  // 0 = the oldest chunk covering the step
  for (const Stored& s : chunks_) {
    if (!s.covers(step)) continue;
    const double w = std::exp(-config_.ensemble_decay * static_cast<double>(i++));
    const auto row = s.chunk.row(static_cast<std::size_t>(step - s.start));
    if (sum.empty()) sum.assign(row.size(), 0.0);
    for (std::size_t j = 0; j < row.size(); ++j) sum[j] += w * row[j];
    weight_sum += w;
  }
  if (sum.empty()) return std::nullopt;
  for (double& v : sum) v /= weight_sum;
  return sum;
}

bool ChunkSchedule::wants_inference(std::int64_t step) const {
  if (!last_request_step_ || config_.mode == ChunkExecution::TemporalEnsemble) return true;
  return step >= *last_request_step_ + static_cast<std::int64_t>(config_.execute_steps);
}

void ChunkSchedule::forget_before(std::int64_t step) {
  // The newest chunk stays: RecedingHorizon needs it to know it has run out.
  while (chunks_.size() > 1 &&
         chunks_.front().start + static_cast<std::int64_t>(chunks_.front().chunk.horizon) <= step)
    chunks_.pop_front();
}

void ChunkSchedule::reset() {
  chunks_.clear();
  last_request_step_.reset();
}

std::optional<std::int64_t> ChunkSchedule::newest_start() const {
  if (chunks_.empty()) return std::nullopt;
  return chunks_.back().start;
}

}  // namespace seedumi
