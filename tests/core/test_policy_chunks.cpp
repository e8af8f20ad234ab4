// Chunk execution against hand-computed sequences: ACT's temporal ensemble
// (weights exp(-m i), oldest chunk first), receding horizon (n steps a
// chunk), and the executor's interpolation, hold and stop.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/policy/chunk_schedule.hpp"
#include "core/policy/policy_executor.hpp"

namespace seedumi {
namespace {

ActionChunk chunk_of(std::vector<double> column) {
  ActionChunk c;
  c.horizon = column.size();
  c.width = 1;
  c.values = std::move(column);
  return c;
}

double at(const ChunkSchedule& s, std::int64_t k) {
  const auto a = s.action_at(k);
  EXPECT_TRUE(a.has_value()) << "step " << k;
  return a ? a->at(0) : std::nan("");
}

TEST(ChunkSchedule, TemporalEnsembleWeighsTheOldestChunkMost) {
  // m = ln 2: weights 1, 1/2, 1/4 for the oldest, next, newest chunk covering a step.
  ChunkSchedule s({ChunkExecution::TemporalEnsemble, std::log(2.0), 1});
  s.add(0, chunk_of({0, 1, 2}));
  s.add(1, chunk_of({10, 11, 12}));
  s.add(2, chunk_of({20, 21, 22}));
  EXPECT_DOUBLE_EQ(at(s, 0), 0.0);
  EXPECT_DOUBLE_EQ(at(s, 1), (1.0 + 0.5 * 10.0) / 1.5);                 // 4
  EXPECT_DOUBLE_EQ(at(s, 2), (2.0 + 0.5 * 11.0 + 0.25 * 20.0) / 1.75);  // 7.142857
  EXPECT_DOUBLE_EQ(at(s, 3), (12.0 + 0.5 * 21.0) / 1.5);                // 15
  EXPECT_DOUBLE_EQ(at(s, 4), 22.0);
  EXPECT_FALSE(s.action_at(5).has_value());
  EXPECT_TRUE(s.wants_inference(3));  // every step
}

TEST(ChunkSchedule, TemporalEnsembleWithActsDecay) {
  ChunkSchedule s({ChunkExecution::TemporalEnsemble, 0.01, 1});
  s.add(0, chunk_of({0, 1}));
  s.add(1, chunk_of({10, 11}));
  const double w1 = std::exp(-0.01);
  EXPECT_NEAR(at(s, 1), (1.0 + w1 * 10.0) / (1.0 + w1), 1e-12);  // 5.4773...
  EXPECT_NEAR(at(s, 1), 5.4775002, 1e-6);                        // by hand: 10.90050 / 1.99005
}

TEST(ChunkSchedule, RecedingHorizonTakesTheNewestChunkAndAsksEveryNSteps) {
  ChunkSchedule s({ChunkExecution::RecedingHorizon, 0.01, 2});
  EXPECT_TRUE(s.wants_inference(0));
  s.note_request(0);
  EXPECT_FALSE(s.wants_inference(1));
  EXPECT_TRUE(s.wants_inference(2));
  s.add(0, chunk_of({0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(at(s, 1), 1.0);
  EXPECT_DOUBLE_EQ(at(s, 3), 3.0);
  EXPECT_FALSE(s.action_at(4).has_value());  // late chunk: hold, no extrapolation
  s.note_request(2);
  s.add(2, chunk_of({20, 21, 22, 23}));
  EXPECT_DOUBLE_EQ(at(s, 1), 1.0);  // the new chunk has not started yet
  EXPECT_DOUBLE_EQ(at(s, 2), 20.0);
  EXPECT_DOUBLE_EQ(at(s, 5), 23.0);
  EXPECT_FALSE(s.action_at(6).has_value());
  // A chunk that arrives late: its rows for past steps are never used.
  s.add(3, chunk_of({30, 31}));
  EXPECT_DOUBLE_EQ(at(s, 4), 31.0);
  EXPECT_FALSE(s.action_at(5).has_value());  // the newest chunk ran out: hold
}

TEST(ChunkSchedule, RefusesBadChunksByName) {
  ChunkSchedule s({ChunkExecution::RecedingHorizon, 0.01, 2});
  EXPECT_THROW(s.add(0, ActionChunk{}), ConfigError);
  s.add(4, chunk_of({1, 2}));
  EXPECT_THROW(s.add(3, chunk_of({1, 2})), ConfigError);
  ActionChunk wide{1, 2, {1, 2}};
  EXPECT_THROW(s.add(5, wide), ConfigError);
  EXPECT_THROW(ChunkSchedule({ChunkExecution::RecedingHorizon, 0.01, 0}), ConfigError);
  EXPECT_THROW(ChunkSchedule({ChunkExecution::TemporalEnsemble, -1.0, 1}), ConfigError);
}

// Returns chunk rows 10 * step + i; can be held back (a slow server) or fail.
class FakePolicy : public Policy {
 public:
  std::size_t horizon = 3;
  bool gated = false;
  std::optional<PolicyFailure> fail;
  const PolicyMetadata& metadata() const override { return meta_; }
  PolicyReply infer(const PolicyObservation& obs) override {
    std::unique_lock lock(m_);
    cv_.wait(lock, [this] { return !gated; });
    if (fail) throw PolicyError(*fail, "server closed the connection (1006)");
    PolicyReply r;
    r.chunk.horizon = horizon;
    r.chunk.width = 1;
    for (std::size_t i = 0; i < horizon; ++i)
      r.chunk.values.push_back(10.0 * static_cast<double>(obs.step) + static_cast<double>(i));
    r.infer_ms = 1.5;
    return r;
  }
  void reset() override {}
  void release() {
    {
      std::lock_guard lock(m_);
      gated = false;
    }
    cv_.notify_all();
  }

 private:
  PolicyMetadata meta_;
  std::mutex m_;
  std::condition_variable cv_;
};

void wait_idle(const PolicyExecutor& e) {
  for (int i = 0; i < 2000 && e.request_in_flight(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(e.request_in_flight());
}

PolicyObservation obs_at(std::int64_t step) {
  PolicyObservation o;
  o.step = step;
  return o;
}

constexpr TimeNs kStep = 100 * kNsPerMs;  // 10 fps

TEST(PolicyExecutor, InterpolatesBetweenStepsAndHoldsWhereNoChunkReaches) {
  FakePolicy p;
  PolicyExecutor e(p, {{ChunkExecution::RecedingHorizon, 0.01, 8}, 10.0});
  e.observe(obs_at(0), 0);
  wait_idle(e);
  ExecutorCommand c = e.command_at(0);
  ASSERT_EQ(c.state, ExecutorState::Running);
  EXPECT_DOUBLE_EQ(c.action.at(0), 0.0);
  c = e.command_at(kStep / 2);
  EXPECT_DOUBLE_EQ(c.action.at(0), 0.5);  // lerp(a0 = 0, a1 = 1)
  c = e.command_at(2 * kStep + kStep / 4);
  ASSERT_EQ(c.state, ExecutorState::Running);
  EXPECT_DOUBLE_EQ(c.action.at(0), 2.0);  // a3 unknown: a2, never extrapolated
  c = e.command_at(3 * kStep);
  EXPECT_EQ(c.state, ExecutorState::Holding);
  EXPECT_DOUBLE_EQ(c.action.at(0), 2.0);  // the last command, held
  const auto records = e.take_records();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].horizon, 3u);
  EXPECT_DOUBLE_EQ(records[0].infer_ms, 1.5);
}

TEST(PolicyExecutor, ASlowPolicyHoldsAndNeverBlocksTheControlThread) {
  FakePolicy p;
  p.gated = true;
  PolicyExecutor e(p, {{ChunkExecution::TemporalEnsemble, 0.01, 1}, 10.0});
  e.observe(obs_at(0), 0);
  const auto begin = std::chrono::steady_clock::now();
  ExecutorCommand c = e.command_at(kStep / 2);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::milliseconds(200));
  EXPECT_EQ(c.state, ExecutorState::Holding);
  EXPECT_TRUE(c.action.empty());
  e.observe(obs_at(1), kStep);  // dropped: step 0 is still in flight
  p.release();
  wait_idle(e);
  c = e.command_at(kStep);  // the step-0 chunk arrives late; its row for step 1 is used
  ASSERT_EQ(c.state, ExecutorState::Running);
  EXPECT_DOUBLE_EQ(c.action.at(0), 1.0);
  const auto records = e.take_records();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].step, 0);
  EXPECT_EQ(records[0].first_used_step, 1);
}

TEST(PolicyExecutor, AFailedInferenceStopsWithTheReason) {
  FakePolicy p;
  PolicyExecutor e(p, {{ChunkExecution::RecedingHorizon, 0.01, 1}, 10.0});
  e.observe(obs_at(0), 0);
  wait_idle(e);
  ASSERT_EQ(e.command_at(0).state, ExecutorState::Running);
  p.fail = PolicyFailure::Disconnected;
  e.observe(obs_at(1), kStep);
  wait_idle(e);
  const ExecutorCommand c = e.command_at(kStep);
  ASSERT_EQ(c.state, ExecutorState::Stopped);
  EXPECT_NE(c.stop_reason.find("disconnected"), std::string::npos) << c.stop_reason;
  EXPECT_NE(c.stop_reason.find("1006"), std::string::npos) << c.stop_reason;
  EXPECT_EQ(e.command_at(2 * kStep).state, ExecutorState::Stopped);  // latched
}

}  // namespace
}  // namespace seedumi
