// Rollouts on a sim task scene, in process: episode i of a run with seed s
// starts from the start of task_episode_seed(s, i) (collect's episode i), the
// RolloutEpisode carries the task, seed, start and the detector's verdict (what
// a campaign counts), the catalog has the success label, and a policy that
// asks the wrist to stay where it started (relative to the first pose) keeps
// the arm there.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/episode/episode_reader.hpp"
#include "drivers/sim/rig_engine.hpp"

namespace seedumi {
namespace {

// Every chunk: the wrist where it started (zero relative pose) and the hand at mid-range.
class StayPolicy : public Policy {
 public:
  StayPolicy() {
    meta_.kind = "test";
    meta_.policy_id = "test:stay";
    meta_.checkpoint_hash = "stay1";
    meta_.backbone = "none";
    meta_.action_width = 26;
  }
  const PolicyMetadata& metadata() const override { return meta_; }
  PolicyReply infer(const PolicyObservation&) override {
    PolicyReply r;
    r.chunk.horizon = 8;
    r.chunk.width = 26;
    const auto& layout = HandLayout::wuji();
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 6; ++j) r.chunk.values.push_back(0.0);
      for (std::size_t j = 0; j < kJointCount; ++j)
        r.chunk.values.push_back(0.5 * (layout.lower_limits()[j] + layout.upper_limits()[j]));
    }
    return r;
  }
  void reset() override {}

 private:
  PolicyMetadata meta_;
};

TEST(SimRolloutTask, EachEpisodeStartsFromItsSeedAndIsJudgedByTheDetector) {
  const std::filesystem::path root =
      std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "sim_rollout_task";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  DataRoot data(root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  RolloutOptions o;
  o.sim_task = load_task_spec(default_task_file("wipe"));
  o.sim_task->duration_s = 1.0;
  o.episodes = 2;
  o.seed = 9;
  o.chunks.mode = ChunkExecution::RecedingHorizon;
  o.chunks.execute_steps = 4;
  StayPolicy policy;
  const RolloutReport report = run_sim_rollouts(store, catalog, policy, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 2u);
  EXPECT_EQ(report.successes, 0);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const RolloutEpisode& e = report.episodes[i];
    EXPECT_EQ(e.end, RolloutEnd::Completed) << e.reason;
    EXPECT_NEAR(e.sim_duration_s, 1.0, 1e-9);
    EXPECT_EQ(e.sim_task, "wipe");
    EXPECT_EQ(e.task_seed, task_episode_seed(9, i));
    const TaskEngine reference(*o.sim_task, e.task_seed);
    ASSERT_EQ(e.start.size(), reference.start_poses().size());
    for (std::size_t b = 0; b < e.start.size(); ++b) {
      EXPECT_EQ(e.start[b].body, reference.start_poses()[b].body);
      EXPECT_EQ(e.start[b].position_m, reference.start_poses()[b].position_m);
    }
    // Nothing held, nothing wiped: the detector says failure, and the catalog agrees.
    ASSERT_TRUE(e.verdict);
    EXPECT_EQ(e.verdict->detector, "wipe_coverage");
    EXPECT_EQ(e.verdict->outcome, TaskOutcome::Failure);
    const auto row = catalog.get_episode(e.uid);
    ASSERT_TRUE(row);
    EXPECT_EQ(row->task, o.sim_task->catalog_task);
    ASSERT_TRUE(row->success);
    EXPECT_FALSE(*row->success);

    const EpisodeReader r = EpisodeReader::open(e.folder / kEpisodeFile);
    EXPECT_EQ(r.header().header.extra.at("sim_task_seed"), std::to_string(e.task_seed));
    const auto poses = r.read_poses("wrist_pose", 0, r.stream("wrist_pose").rows);
    ASSERT_GT(poses.size(), 50u);
    double moved_m = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = poses.back().position_m[k] - poses.front().position_m[k];
      moved_m += d * d;
    }
    EXPECT_LT(std::sqrt(moved_m), 0.005) << "the arm left the start it was told to keep";
  }
  EXPECT_NE(report.episodes[0].start[0].position_m, report.episodes[1].start[0].position_m);
}

}  // namespace
}  // namespace seedumi
