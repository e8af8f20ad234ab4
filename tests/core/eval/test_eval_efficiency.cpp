// Collection efficiency against a hand-made catalog with known times:
//   SEED-UMI, session A (alice): 4 demos of 60 s, 10 s apart -> span 270 s, 3 successes
//   SEED-UMI, session B (bob):   0-100 s and 150-300 s       -> span 300 s, 2 successes
//   T, session C (alice):        0-200, 250-500, 550-900 s   -> span 900 s, 1 success,
//                                                               1 failure, 1 unlabelled
// SEED-UMI: 5 successes in 570 s = 5 / (570/1800) = 15.789 per 30 min (alice 20, bob 12);
// T: 1 in 900 s = 2.0 per 30 min; raw ratio 7.895; with P+ 0.8 and T 0.4 rollout success,
// normalised 15.789. Ignored: a discarded demo, one still recording, a rollout, a calibration
// demo (no task).
#include <gtest/gtest.h>

#include "core/catalog/catalog.hpp"
#include "core/eval/efficiency.hpp"
#include "tests/core/eval/eval_test_support.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
using eval_test::kT0;

namespace {

struct Collection {
  test::TempDir dir;
  Catalog catalog{dir.path() / "catalog.sqlite"};
  int next = 0;

  std::string session(const std::string& op, TimeNs start_ns) {
    const std::string uid = make_session_uid(start_ns, static_cast<std::uint32_t>(++next));
    catalog.create_session({uid, start_ns, std::nullopt, op, "sim", ""});
    return uid;
  }
  // An episode from from_s to to_s after the session's start.
  std::string episode(const std::string& session_uid, EpisodeKind kind, const std::string& op,
                      TimeNs base_ns, double from_s, double to_s, std::optional<bool> label,
                      EpisodeStatus status = EpisodeStatus::Complete,
                      const std::string& task = "ball_throwing") {
    EpisodeRecord e;
    e.uid = make_episode_uid(base_ns + static_cast<TimeNs>(from_s * 1e9),
                             static_cast<std::uint32_t>(++next));
    e.session_uid = session_uid;
    e.kind = kind;
    e.task = task;
    e.operator_name = op;
    e.started_ns = base_ns + static_cast<TimeNs>(from_s * 1e9);
    catalog.begin_episode(e);
    if (status != EpisodeStatus::Recording)
      catalog.finish_episode(e.uid, EpisodeStatus::Complete,
                             base_ns + static_cast<TimeNs>(to_s * 1e9), "s/" + e.uid);
    if (status == EpisodeStatus::Discarded) catalog.discard(e.uid);
    if (label) catalog.set_success(e.uid, label);
    return e.uid;
  }
};

void fill(Collection& c) {
  const TimeNs a0 = kT0, b0 = kT0 + 3600 * kNsPerSecond, c0 = kT0 + 7200 * kNsPerSecond;
  const std::string a = c.session("alice", a0), b = c.session("bob", b0),
                    t = c.session("alice", c0);
  const auto demo = EpisodeKind::HumanDemo;
  for (int i = 0; i < 4; ++i) c.episode(a, demo, "alice", a0, i * 70.0, i * 70.0 + 60.0, i != 2);
  c.episode(a, demo, "alice", a0, 280, 2000, true, EpisodeStatus::Discarded);
  c.episode(a, demo, "alice", a0, 2000, 0, true, EpisodeStatus::Recording);
  c.episode(b, demo, "bob", b0, 0, 100, true);
  c.episode(b, demo, "bob", b0, 150, 300, true);
  c.episode(b, EpisodeKind::Rollout, "", b0, 400, 1400, true);
  // A calibration demo (no task) after bob's last: not a task demo, so it neither counts nor
  // stretches the session's span.
  c.episode(b, demo, "bob", b0, 1500, 1600, true, EpisodeStatus::Complete, "");
  const auto teleop = EpisodeKind::Teleoperation;
  c.episode(t, teleop, "alice", c0, 0, 200, true);
  c.episode(t, teleop, "alice", c0, 250, 500, false);
  c.episode(t, teleop, "alice", c0, 550, 900, std::nullopt);
}

}  // namespace

TEST(EvalEfficiency, SuccessesPerThirtyMinutesPerMethodAndOperator) {
  Collection c;
  fill(c);
  const EfficiencyReport r = compute_efficiency(c.catalog.list_episodes(), "", std::nullopt);
  ASSERT_EQ(r.methods.size(), 2u);
  const EfficiencyRow& seed = r.methods[0];
  EXPECT_EQ(seed.method, "SEED-UMI");
  EXPECT_EQ(seed.sessions, 2);
  EXPECT_EQ(seed.episodes, 6);
  EXPECT_EQ(seed.successes, 5);
  EXPECT_NEAR(seed.collection_s, 570.0, 1e-6);
  EXPECT_NEAR(*seed.successes_per_window, 5.0 / (570.0 / 1800.0), 1e-9);
  const EfficiencyRow& t = r.methods[1];
  EXPECT_EQ(t.method, "T");
  EXPECT_EQ(t.successes, 1);
  EXPECT_EQ(t.unlabelled, 1);
  EXPECT_NEAR(t.collection_s, 900.0, 1e-6);
  EXPECT_NEAR(*t.successes_per_window, 2.0, 1e-9);
  EXPECT_NEAR(*r.raw_ratio, 15.789473684 / 2.0, 1e-6);
  EXPECT_FALSE(r.normalised_ratio);

  ASSERT_EQ(r.operators.size(), 3u);
  EXPECT_EQ(r.operators[0].operator_name, "alice");
  EXPECT_NEAR(*r.operators[0].successes_per_window, 20.0, 1e-9);
  EXPECT_EQ(r.operators[1].operator_name, "bob");
  EXPECT_NEAR(*r.operators[1].successes_per_window, 12.0, 1e-9);
  EXPECT_EQ(r.operators[2].method, "T");
}

TEST(EvalEfficiency, NormalisesByTheCampaignsRolloutSuccess) {
  Collection c;
  fill(c);
  const EfficiencyReport r =
      compute_efficiency(c.catalog.list_episodes(), "", PolicySuccess{"camp", 0.8, 0.4});
  EXPECT_NEAR(*r.normalised_ratio, *r.raw_ratio * 2.0, 1e-9);
  EXPECT_NEAR(*r.normalised_seed_umi_per_window, 2.0 * 5.0 / (570.0 / 1800.0), 1e-9);
  const std::string md = efficiency_markdown(r);
  EXPECT_NE(md.find("Raw ratio SEED-UMI / T: 7.89x"), std::string::npos) << md;
  EXPECT_NE(md.find("Success-normalised ratio (raw x P+ / T): 15.79x"), std::string::npos) << md;
  EXPECT_NE(efficiency_csv(r).find("SEED-UMI,,2,6,5,0,570.000,15.7895"), std::string::npos)
      << efficiency_csv(r);
  // T's rollouts never succeeding: no normalised ratio rather than a division by zero.
  EXPECT_FALSE(compute_efficiency(c.catalog.list_episodes(), "", PolicySuccess{"camp", 0.8, 0.0})
                   .normalised_ratio);
  // Another task: nothing collected, no ratio.
  EXPECT_FALSE(
      compute_efficiency(c.catalog.list_episodes(), "table_cleaning", std::nullopt).raw_ratio);
}
