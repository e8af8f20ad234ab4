// Rollouts on the sim robot hand: a `rollout` episode with the policy's id,
// checkpoint and chunk timing; the hand follows the chunks through the guard;
// a failing policy, the e-stop and a cancel each end the rollout with a reason.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/jobs/cancel_token.hpp"

namespace seedumi {
namespace {

// Every chunk: the wrist at the origin and the hand at the middle of its range.
class MidRangePolicy : public Policy {
 public:
  std::atomic<int> calls{0};
  std::atomic<int> fail_after{-1};
  MidRangePolicy() {
    meta_.kind = "test";
    meta_.policy_id = "test:mid-range";
    meta_.checkpoint_hash = "abc123";
    meta_.backbone = "act";
    meta_.action_width = 26;
  }
  const PolicyMetadata& metadata() const override { return meta_; }
  PolicyReply infer(const PolicyObservation& obs) override {
    if (obs.sample.image_rgb.size() != 224u * 224u * 3u)
      throw PolicyError(PolicyFailure::BadObservation, "no image");
    if (fail_after >= 0 && calls >= fail_after)
      throw PolicyError(PolicyFailure::Disconnected, "policy server ws://test: connection lost");
    ++calls;
    PolicyReply r;
    r.chunk.horizon = 8;
    r.chunk.width = 26;
    const auto& layout = HandLayout::wuji();
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 6; ++j) r.chunk.values.push_back(0.0);
      for (std::size_t j = 0; j < kJointCount; ++j)
        r.chunk.values.push_back(0.5 * (layout.lower_limits()[j] + layout.upper_limits()[j]));
    }
    r.infer_ms = 0.5;
    return r;
  }
  void reset() override {}

 private:
  PolicyMetadata meta_;
};

struct Rig {
  std::filesystem::path root;
  std::unique_ptr<DataRoot> data;
  std::unique_ptr<EpisodeStore> store;
  std::unique_ptr<Catalog> catalog;
  explicit Rig(const std::string& name)
      : root(std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / name) {
    std::filesystem::remove_all(root);
    std::filesystem::create_directories(root);
    data = std::make_unique<DataRoot>(root);
    store = std::make_unique<EpisodeStore>(*data);
    catalog = std::make_unique<Catalog>(data->catalog_path());
  }
};

RolloutOptions short_rollout() {
  RolloutOptions o;
  o.duration_s = 1.0;
  o.condition = "P+";
  o.task = "ball_throwing";
  o.chunks.mode = ChunkExecution::RecedingHorizon;
  o.chunks.execute_steps = 4;
  return o;
}

TEST(SimRollout, RecordsARolloutEpisodeWithThePolicyAndItsChunkTiming) {
  Rig rig("sim_rollout");
  MidRangePolicy policy;
  const RolloutReport report =
      run_sim_rollouts(*rig.store, *rig.catalog, policy, short_rollout(), CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);
  const RolloutEpisode& e = report.episodes[0];
  EXPECT_EQ(e.end, RolloutEnd::Completed) << e.reason;
  EXPECT_NEAR(e.sim_duration_s, 1.0, 1e-9);
  EXPECT_GE(e.policy_steps, 29);
  EXPECT_GE(e.inferences, 5u);  // every 4 steps of 30
  EXPECT_EQ(e.dropped, 0u);
  EXPECT_GE(e.frames, 30u);

  const auto row = rig.catalog->get_episode(e.uid);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->kind, EpisodeKind::Rollout);
  EXPECT_EQ(row->task, "ball_throwing");
  const EpisodeReader r = EpisodeReader::open(e.folder / kEpisodeFile);
  const auto p = nlohmann::json::parse(r.header().header.extra.at("rollout_policy"));
  EXPECT_EQ(p["policy_id"], "test:mid-range");
  EXPECT_EQ(p["checkpoint_hash"], "abc123");
  EXPECT_EQ(p["condition"], "P+");
  EXPECT_EQ(p["execution"], "receding_horizon");
  std::size_t chunk_marks = 0;
  for (const auto& ev : r.read_events("events", 0, r.stream("events").rows))
    if (ev.kind == EventKind::Mark && ev.text.find("\"latency_ms\"") != std::string::npos)
      ++chunk_marks;
  EXPECT_EQ(chunk_marks, e.inferences);
  // The hand went toward the middle of its range, through the guard.
  const auto commands = r.read_commands("robot_commands", 0, r.stream("robot_commands").rows);
  ASSERT_FALSE(commands.empty());
  const auto& layout = HandLayout::wuji();
  const double mid0 = 0.5 * (layout.lower_limits()[0] + layout.upper_limits()[0]);
  EXPECT_NEAR(commands.back().position_rad[0], mid0, 0.05);
}

TEST(SimRollout, AFailingPolicyStopsTheRolloutWithItsReason) {
  Rig rig("sim_rollout_fail");
  MidRangePolicy policy;
  policy.fail_after = 2;
  RolloutOptions o = short_rollout();
  o.episodes = 3;
  const RolloutReport report = run_sim_rollouts(*rig.store, *rig.catalog, policy, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);  // stops the run: the operator looks first
  EXPECT_EQ(report.episodes[0].end, RolloutEnd::PolicyStopped);
  EXPECT_NE(report.episodes[0].reason.find("connection lost"), std::string::npos)
      << report.episodes[0].reason;
  EXPECT_LT(report.episodes[0].sim_duration_s, 1.0);
  const auto row = rig.catalog->get_episode(report.episodes[0].uid);
  ASSERT_TRUE(row);
  EXPECT_NE(row->notes.find("connection lost"), std::string::npos) << row->notes;
}

TEST(SimRollout, EStopAndCancelEndTheRolloutInProgress) {
  Rig rig("sim_rollout_stop");
  MidRangePolicy policy;
  std::atomic<bool> estop{false};
  std::thread presser([&estop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    estop = true;
  });
  const RolloutReport stopped =
      run_sim_rollouts(*rig.store, *rig.catalog, policy, short_rollout(), CancelToken{}, &estop);
  presser.join();
  ASSERT_EQ(stopped.episodes.size(), 1u);
  EXPECT_EQ(stopped.episodes[0].end, RolloutEnd::EStopped);
  EXPECT_LT(stopped.episodes[0].sim_duration_s, 0.9);

  CancelSource source;
  std::thread canceller([&source] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    source.cancel();
  });
  RolloutOptions o = short_rollout();
  o.episodes = 2;
  const RolloutReport cancelled =
      run_sim_rollouts(*rig.store, *rig.catalog, policy, o, source.token());
  canceller.join();
  ASSERT_EQ(cancelled.episodes.size(), 1u);
  EXPECT_EQ(cancelled.episodes[0].end, RolloutEnd::Cancelled);
  EXPECT_TRUE(cancelled.cancelled);
  const auto row = rig.catalog->get_episode(cancelled.episodes[0].uid);
  ASSERT_TRUE(row);  // the rollout in progress was filed
  EXPECT_EQ(row->status, EpisodeStatus::Complete);
}

TEST(SimRollout, RefusesAPolicyOfAnotherWidthAndBadOptions) {
  Rig rig("sim_rollout_bad");
  MidRangePolicy policy;
  RolloutOptions o = short_rollout();
  o.sample.wrist_rotation = WristRotation::Rot6d;  // 29-wide actions
  EXPECT_THROW(run_sim_rollouts(*rig.store, *rig.catalog, policy, o, CancelToken{}), ConfigError);
  o = short_rollout();
  o.condition = "X";
  EXPECT_THROW(run_sim_rollouts(*rig.store, *rig.catalog, policy, o, CancelToken{}), ConfigError);
}

}  // namespace
}  // namespace seedumi
