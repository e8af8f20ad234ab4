// The teleoperation loop, deterministic: a known learned mapping, a fake hand, time passed in.
#include <gtest/gtest.h>

#include "app/pipelines/teleop/teleop_loop.hpp"
#include "tests/app/pipelines/calibration/paired_replay_test_data.hpp"
#include "tests/app/pipelines/teleop/teleop_test_util.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;

namespace {

constexpr TimeNs kT0 = 1'000 * kNsPerSecond;  // host clock origin of the test

TeleopOptions fast_options() {
  TeleopOptions o;
  // A step bound the synthetic motion never reaches, so each output is the mapping's command.
  o.guard.max_step_rad_per_tick = 0.1;
  o.arm = ArmFollow::Off;
  return o;
}

JointVector clamp_safe(const JointVector& q, const CommandGuardConfig& config) {
  const CommandGuard guard(config);
  JointVector out{};
  for (std::size_t j = 0; j < kJointCount; ++j)
    out[j] = std::clamp(q[j], guard.safe_lower_rad()[j], guard.safe_upper_rad()[j]);
  return out;
}

class TeleopLoopTest : public ::testing::Test {
 protected:
  TeleopLoopTest() {
    folder_ = dir_.path() / "mappings" / "tiny-map";
    test::write_tiny_artifact(folder_, 4);
  }
  ReplayMapping load() { return ReplayMapping::load({ReplayMappingKind::Learned, folder_}, 4); }
  // Feeds sample i (1 kHz) and steps the loop 0.2 ms after it arrived.
  TeleopState feed(TeleopLoop& loop, int i) {
    const TimeNs t = static_cast<TimeNs>(i) * kNsPerMs;
    loop.on_human(test::human_sample(t, kT0 + t, test::synthetic_encoders(t * 1e-9), i));
    return loop.step(kT0 + t + 200'000);
  }
  TeleopState idle(TeleopLoop& loop, int i) {
    return loop.step(kT0 + static_cast<TimeNs>(i) * kNsPerMs + 200'000);
  }
  test::TempDir dir_;
  std::filesystem::path folder_;
};

TEST_F(TeleopLoopTest, HandCommandIsTheMappingsOutputForTheEncoderHistory) {
  auto mapper = learned_teleop_mapper(load());
  ReplayMapping reference = load();
  const TeleopOptions o = fast_options();
  // The hand starts where the mapping's first command puts it, so no step is ever bounded.
  const auto first = load().command({0.0, test::synthetic_encoders(0.0)});
  ASSERT_TRUE(first);
  test::FakeHand hand(clamp_safe(*first, o.guard));
  TeleopLoop loop(*mapper, hand, nullptr, o);
  ASSERT_EQ(loop.start(kT0), ArmResult::Armed);
  EXPECT_EQ(loop.stats().mapping, TeleopMapping::Learned);
  EXPECT_EQ(loop.stats().mapping_uid, "tiny-map");
  for (int i = 0; i < 300; ++i) {
    const double t_s = i * 1e-3;
    const auto want = reference.command({t_s, test::synthetic_encoders(t_s)});
    ASSERT_TRUE(want);
    ASSERT_EQ(feed(loop, i), TeleopState::Running);
    if (i < 2) continue;  // the guard starts from the measured position
    const JointVector expected = clamp_safe(*want, o.guard);
    const JointVector got = hand.position();
    for (std::size_t j = 0; j < kJointCount; ++j)
      ASSERT_NEAR(got[j], expected[j], 1e-9) << "sample " << i << " joint " << j;
  }
  const TeleopStats s = loop.stats();
  EXPECT_EQ(s.mapped_commands, 300u);
  EXPECT_EQ(s.guard.counters.rejected_nonfinite, 0u);
  EXPECT_EQ(s.guard.state, GuardState::Tracking);
}

TEST_F(TeleopLoopTest, CommandsPassTheGuardLimitsAndStepBound) {
  // A mapping that asks for far outside the limits, in one jump: the guard clamps and bounds it.
  class Wild final : public TeleopMapper {
   public:
    TeleopMapping kind() const override { return TeleopMapping::Learned; }
    const std::string& uid() const override { return uid_; }
    void reset() override {}
    std::optional<JointVector> command(const TimedEncoderReading&) override {
      JointVector q{};
      q.fill(50.0);
      return q;
    }
    std::string uid_ = "wild";
  } wild;
  const JointVector start = test::synthetic_encoders(0.0);
  test::FakeHand hand(start);
  TeleopOptions o;
  o.arm = ArmFollow::Off;
  TeleopLoop loop(wild, hand, nullptr, o);
  ASSERT_EQ(loop.start(kT0), ArmResult::Armed);
  for (int i = 0; i < 5; ++i) feed(loop, i);
  const JointVector got = hand.position();
  const CommandGuard limits(o.guard);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LE(got[j], limits.safe_upper_rad()[j] + 1e-12);
    // Five ticks, the first at the measured position: at most four bounded steps.
    EXPECT_LE(std::abs(got[j] - start[j]), 4 * o.guard.max_step_rad_per_tick + 1e-9);
  }
  EXPECT_GT(loop.stats().guard.counters.clamped, 0u);
  EXPECT_GT(loop.stats().guard.counters.step_limited, 0u);
}

TEST_F(TeleopLoopTest, LosingTheHumanStreamHoldsTheRobotAndNeverResumesByItself) {
  auto mapper = learned_teleop_mapper(load());
  test::FakeHand hand(test::synthetic_encoders(0.0));
  TeleopOptions o = fast_options();
  o.human_stream_timeout_ns = 20 * kNsPerMs;
  TeleopLoop loop(*mapper, hand, nullptr, o);
  ASSERT_EQ(loop.start(kT0), ArmResult::Armed);
  int i = 0;
  for (; i < 200; ++i) ASSERT_EQ(feed(loop, i), TeleopState::Running);
  const JointVector last = hand.position();
  // Silence: the watchdog trips after 20 ms.
  TeleopState s = TeleopState::Running;
  for (int k = 0; k < 40; ++k) s = idle(loop, i++);
  EXPECT_EQ(s, TeleopState::HumanStreamLost);
  EXPECT_EQ(loop.stats().stream_losses, 1u);
  EXPECT_FALSE(loop.stats().stop_reason.empty());
  // The stream comes back with the hand moving on: the robot stays where it was told last.
  for (int k = 0; k < 300; ++k) ASSERT_EQ(feed(loop, i++), TeleopState::HumanStreamLost);
  EXPECT_EQ(hand.position(), last);
  EXPECT_EQ(loop.stats().mapped_commands, 200u);
  // An explicit operator resume on a live stream: commands flow again.
  loop.request_resume();
  ASSERT_EQ(feed(loop, i++), TeleopState::Running);
  for (int k = 0; k < 50; ++k) ASSERT_EQ(feed(loop, i++), TeleopState::Running);
  EXPECT_NE(hand.position(), last);
  EXPECT_EQ(loop.stats().resumes, 1u);
}

TEST_F(TeleopLoopTest, ResumeIsRefusedWhileTheStreamIsStillDead) {
  auto mapper = learned_teleop_mapper(load());
  test::FakeHand hand(test::synthetic_encoders(0.0));
  TeleopOptions o = fast_options();
  o.human_stream_timeout_ns = 20 * kNsPerMs;
  TeleopLoop loop(*mapper, hand, nullptr, o);
  ASSERT_EQ(loop.start(kT0), ArmResult::Armed);
  int i = 0;
  for (; i < 10; ++i) feed(loop, i);
  for (int k = 0; k < 40; ++k) idle(loop, i++);
  ASSERT_EQ(loop.state(), TeleopState::HumanStreamLost);
  loop.request_resume();
  EXPECT_EQ(idle(loop, i++), TeleopState::HumanStreamLost);
  EXPECT_EQ(loop.resume_refusals(), 1u);
}

TEST_F(TeleopLoopTest, EStopDisablesTheHandAtOnceAndStopsTheLoop) {
  auto mapper = learned_teleop_mapper(load());
  test::FakeHand hand(test::synthetic_encoders(0.0));
  TeleopLoop loop(*mapper, hand, nullptr, fast_options());
  ASSERT_EQ(loop.start(kT0), ArmResult::Armed);
  int i = 0;
  for (; i < 50; ++i) feed(loop, i);
  ASSERT_TRUE(hand.enabled());
  loop.estop();
  EXPECT_FALSE(hand.enabled());  // before the loop runs again
  EXPECT_EQ(hand.disables(), 1);
  const std::uint64_t sent = hand.targets();
  for (int k = 0; k < 50; ++k) EXPECT_EQ(feed(loop, i++), TeleopState::EStopped);
  EXPECT_EQ(hand.targets(), sent);
  EXPECT_FALSE(hand.enabled());
  loop.request_resume();
  EXPECT_EQ(feed(loop, i++), TeleopState::EStopped);
  EXPECT_EQ(loop.stats().state, TeleopState::EStopped);
  EXPECT_EQ(loop.stats().guard.state, GuardState::EStopped);
}

TEST(LatencyRecorder, PercentilesAreNearestRankWithinABucket) {
  LatencyRecorder r;
  for (int i = 1; i <= 100; ++i) r.add(static_cast<TimeNs>(i) * 100'000);  // 0.1 .. 10 ms
  const LatencySummary s = r.summary();
  EXPECT_EQ(s.count, 100u);
  EXPECT_NEAR(s.p50_ms, 5.0, 0.011);
  EXPECT_NEAR(s.p99_ms, 9.9, 0.011);
  EXPECT_DOUBLE_EQ(s.max_ms, 10.0);
}

TEST(ResponseDetector, MeasuresTheDeadTimeOfAStepAfterStillness) {
  ResponseDetector d;
  JointVector cmd{};
  JointVector enc{};
  const TimeNs dead_ns = 7 * kNsPerMs;
  std::vector<std::pair<TimeNs, JointVector>> in_flight;
  // 1 kHz: still for 100 ms, then a ramp of 2 rad/s on joint 3; the robot copies the command
  // 7 ms later.
  for (int i = 0; i < 300; ++i) {
    const TimeNs t = kT0 + static_cast<TimeNs>(i) * kNsPerMs;
    if (i >= 100) cmd[3] = 0.002 * (i - 100);
    d.on_command(cmd, t, t - 100'000);
    in_flight.push_back({t + dead_ns, cmd});
    while (!in_flight.empty() && in_flight.front().first <= t) {
      enc = in_flight.front().second;
      in_flight.erase(in_flight.begin());
    }
    d.on_robot_position(enc, t);
  }
  const LatencySummary s = d.command_to_response().summary();
  ASSERT_EQ(s.count, 1u);
  EXPECT_GE(s.p50_ms, 7.0);
  EXPECT_LE(s.p50_ms, 7.02);  // a pure delay: the crossing-to-crossing time is the delay
  EXPECT_GT(d.sample_to_response().summary().p50_ms, s.p50_ms);
}

}  // namespace
