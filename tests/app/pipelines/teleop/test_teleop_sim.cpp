// The teleoperation loop live on the simulated rig, through the device interfaces and the
// runner thread: the latency it measures against the transport delay the rig was given.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "app/pipelines/teleop/teleop_runner.hpp"
#include "drivers/sim/sim_rig.hpp"

using namespace seedumi;

namespace {

class NullSink final : public SampleSink {
 public:
  void on_encoders(EncoderSide, const EncoderSample&) override {}
  void on_command(const JointCommandSample&) override {}
  void on_joint_state(const JointStateSample&) override {}
  void on_pose(const PoseSample&) override {}
  void on_frame(const FrameSample&) override {}
  void on_event(const EventSample&) override {}
};

// The sink the rig is built with, pointed at the tap once the loop exists.
class Forward final : public SampleSink {
 public:
  SampleSink* to = nullptr;
  NullSink none;
  SampleSink& target() { return to ? *to : none; }
  void on_encoders(EncoderSide s, const EncoderSample& x) override { target().on_encoders(s, x); }
  void on_command(const JointCommandSample& x) override { target().on_command(x); }
  void on_joint_state(const JointStateSample& x) override { target().on_joint_state(x); }
  void on_pose(const PoseSample& x) override { target().on_pose(x); }
  void on_frame(const FrameSample& x) override { target().on_frame(x); }
  void on_event(const EventSample& x) override { target().on_event(x); }
};

// The operator's encoders (robot-unit space, so the ideal mapping reproduces the posture):
// hold a posture 250 ms, move to the other one over 60 ms, and so on: clean motion onsets.
JointVector posture(const ExoskeletonUnit& unit, int which) {
  const HandLayout layout = HandLayout::wuji();
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double lo = layout.lower_limits()[j];
    const double hi = layout.upper_limits()[j];
    q[j] = lo + (hi - lo) * (which ? 0.55 : 0.35);
  }
  return unit.static_reading(q);
}

struct LiveRun {
  TeleopStats stats;
  std::uint64_t samples = 0;
};

LiveRun run_live(double transport_ms, double servo_ms, double seconds) {
  SimRigConfig config;
  config.drive = RobotDrive::External;
  config.latency.hand_transport_delay_ms = transport_ms;
  config.latency.servo_delay_ms = servo_ms;
  Forward forward;
  SimRig rig(config, forward);
  auto mapper = sim_ideal_debug_mapper(config.robot_exo_seed);
  TeleopOptions o;
  TeleopLoop loop(*mapper, rig.hand(), &rig.arm(), o);
  TeleopTap tap(nullptr, HumanInput::External);
  tap.attach(&loop);
  forward.to = &tap;
  rig.start();
  const ExoskeletonUnit unit(config.robot_exo_seed);
  const JointVector a = posture(unit, 0);
  const JointVector b = posture(unit, 1);
  // Let the robot settle at the first posture before the loop starts.
  rig.hand().set_targets(unit.static_inverse(a));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  TeleopRunner runner(loop);
  runner.start();
  LiveRun out;
  const TimeNs start = monotonic_now_ns();
  TimeNs next = start;
  std::uint32_t seq = 0;
  while (next - start < static_cast<TimeNs>(seconds * 1e9)) {
    std::this_thread::sleep_until(
        std::chrono::steady_clock::time_point(std::chrono::nanoseconds(next)));
    const TimeNs now = monotonic_now_ns();
    const double t_s = static_cast<double>(now - start) * 1e-9;
    const double cycle = std::fmod(t_s, 0.62);
    const int from = static_cast<int>(std::fmod(t_s, 1.24) >= 0.62);
    const double s = std::clamp((cycle - 0.25) / 0.06, 0.0, 1.0);
    const JointVector& p = from ? b : a;
    const JointVector& q = from ? a : b;
    JointVector e{};
    for (std::size_t j = 0; j < kJointCount; ++j) e[j] = p[j] + (q[j] - p[j]) * s;
    EncoderSample sample;
    sample.t = {now - start, now};
    sample.seq = seq++;
    sample.angle_rad = e;
    loop.on_human(sample);
    next += kNsPerMs;
  }
  runner.stop("test over");
  rig.stop();
  out.stats = loop.stats();
  out.samples = seq;
  std::cerr << "transport " << transport_ms << " ms, servo " << servo_ms
            << " ms: " << format_teleop_stats(out.stats) << ", onsets " << out.stats.response_onsets
            << "\n";
  return out;
}

TEST(TeleopSim, MeasuredResponseIsAtLeastTheConfiguredTransportDelay) {
  const LiveRun r = run_live(5.0, 0.0, 3.0);
  const TeleopStats& s = r.stats;
  EXPECT_EQ(s.state, TeleopState::Finished) << s.stop_reason;
  EXPECT_EQ(s.mapping, TeleopMapping::SimIdealDebug);
  EXPECT_GT(s.mapped_commands, r.samples / 2);
  ASSERT_GT(s.sample_to_command.count, 1000u);
  EXPECT_LT(s.sample_to_command.p50_ms, 5.0);  // the studio's own part is sub-millisecond
  ASSERT_GT(s.command_to_response.count, 5u) << format_teleop_stats(s);
  EXPECT_GE(s.command_to_response.p50_ms, 5.0) << format_teleop_stats(s);
  EXPECT_LT(s.command_to_response.p50_ms, 60.0) << format_teleop_stats(s);
  EXPECT_GE(s.sample_to_response.p50_ms, s.command_to_response.p50_ms);
  EXPECT_EQ(s.guard.counters.faults, 0u);
  EXPECT_GT(s.arm_targets_sent, 0u);
}

TEST(TeleopSim, ServoDelayAddsToTheMeasuredResponse) {
  const LiveRun fast = run_live(0.0, 0.0, 2.5);
  const LiveRun slow = run_live(5.0, 10.0, 2.5);
  ASSERT_GT(fast.stats.command_to_response.count, 5u);
  ASSERT_GT(slow.stats.command_to_response.count, 5u);
  EXPECT_GE(slow.stats.command_to_response.p50_ms, 15.0) << format_teleop_stats(slow.stats);
  EXPECT_GT(slow.stats.command_to_response.p50_ms, fast.stats.command_to_response.p50_ms + 10.0)
      << format_teleop_stats(fast.stats) << "\n"
      << format_teleop_stats(slow.stats);
}

TEST(TeleopSim, EStopStopsTheRunnerAndLimpsTheHand) {
  SimRigConfig config;
  config.drive = RobotDrive::External;
  Forward forward;
  SimRig rig(config, forward);
  auto mapper = sim_ideal_debug_mapper(config.robot_exo_seed);
  TeleopLoop loop(*mapper, rig.hand(), &rig.arm());
  TeleopTap tap(nullptr, HumanInput::FromRig);
  tap.attach(&loop);
  forward.to = &tap;
  rig.start();
  TeleopRunner runner(loop);
  runner.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(loop.state(), TeleopState::Running);
  loop.estop();
  EXPECT_FALSE(rig.hand().enabled());
  for (int i = 0; i < 100 && runner.running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_FALSE(runner.running());
  EXPECT_EQ(loop.state(), TeleopState::EStopped);
  runner.stop();
  EXPECT_EQ(loop.state(), TeleopState::EStopped);  // a stop after the e-stop does not relabel it
  rig.stop();
}

}  // namespace
