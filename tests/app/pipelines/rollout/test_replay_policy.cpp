// The replay policy plays exactly the exported actions, chunk by chunk, and
// holds the last one past the end.
#include <gtest/gtest.h>

#include "app/pipelines/collect/collect_task.hpp"
#include "core/errors.hpp"
#include "core/policy/replay_policy.hpp"

namespace seedumi {
namespace {

TEST(ReplayPolicy, ChunksAreTheExportedActions) {
  const std::filesystem::path root =
      std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "replay_policy";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  DataRoot data(root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  CollectOptions o;
  o.task = load_task_spec(default_task_file("ball"));
  o.task.duration_s = 1.0;
  o.seed = 4;
  const CollectReport report = collect_task_demos(store, catalog, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);

  SamplerConfig config;
  config.state_source = EncoderSide::Human;
  config.command_source = CommandSource::External;
  JointVector a{}, b{};
  a.fill(0.1);
  b.fill(0.5);
  config.external_commands.t_ns = {0, 500 * kNsPerMs,
                                   60 * kNsPerSecond};  // a step in the hand command at 0.5 s
  config.external_commands.position_rad = {a, b, b};
  ReplayPolicy policy(report.episodes[0].folder, config, 8);
  EXPECT_EQ(policy.metadata().policy_id, "replay:" + report.episodes[0].uid);

  std::vector<std::vector<double>> exported;
  {
    EpisodeSampler sampler = EpisodeSampler::open(report.episodes[0].folder, config);
    EpisodeSample s;
    while (sampler.next(s)) exported.push_back(s.action.values);
  }
  ASSERT_EQ(policy.step_count(), exported.size());
  ASSERT_GT(exported.size(), 20u);
  const std::size_t n = exported.size();
  for (std::int64_t k : {std::int64_t{0}, std::int64_t{7}, static_cast<std::int64_t>(n - 3)}) {
    PolicyObservation obs;
    obs.step = k;
    const PolicyReply r = policy.infer(obs);
    ASSERT_EQ(r.chunk.width, action_width(config.sample));
    ASSERT_EQ(r.chunk.horizon, std::min<std::size_t>(8, n - static_cast<std::size_t>(k)));
    for (std::size_t i = 0; i < r.chunk.horizon; ++i) {
      const auto row = r.chunk.row(i);
      EXPECT_EQ(std::vector<double>(row.begin(), row.end()),
                exported[static_cast<std::size_t>(k) + i])
          << "step " << k << " row " << i;
    }
  }
  // The hand command steps from 0.1 to 0.5 rad at 0.5 s: the replay carries it.
  EXPECT_DOUBLE_EQ(policy.action(0).back(), 0.1);
  EXPECT_DOUBLE_EQ(policy.action(n - 1).back(), 0.5);
  PolicyObservation past;
  past.step = static_cast<std::int64_t>(n + 5);
  const PolicyReply held = policy.infer(past);
  ASSERT_EQ(held.chunk.horizon, 1u);
  EXPECT_EQ(held.chunk.values, exported.back());
  EXPECT_THROW(ReplayPolicy(report.episodes[0].folder, config, 0), ConfigError);
}

}  // namespace
}  // namespace seedumi
