// The rig engine (one deterministic tick at a time) and the live SimRig
// facade: streams, rates by construction, schedule, external drive, devices.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "core/errors.hpp"
#include "drivers/sim/sim_rig.hpp"

using namespace seedumi;

namespace {

struct CountingSink : SampleSink {
  std::atomic<std::uint64_t> human{0}, robot{0}, commands{0}, states{0}, poses{0};
  std::mutex mutex;
  std::vector<std::string> events;
  void on_encoders(EncoderSide side, const EncoderSample&) override {
    (side == EncoderSide::Human ? human : robot).fetch_add(1);
  }
  void on_command(const JointCommandSample&) override { commands.fetch_add(1); }
  void on_joint_state(const JointStateSample&) override { states.fetch_add(1); }
  void on_pose(const PoseSample&) override { poses.fetch_add(1); }
  void on_frame(const FrameSample&) override {}
  void on_event(const EventSample& e) override {
    std::lock_guard lock(mutex);
    events.push_back(e.text);
  }
};

// Waits for a condition; the generous limit only guards against a hang.
template <class F>
bool eventually(F condition) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

SimRigConfig short_schedule() {
  SimRigConfig c;
  RigActivity wave = gesture_activity(Gesture::OpenClose);
  wave.gesture.duration_s = 1.0;
  RigActivity ball = grasp_activity(SimObject::RubberBall);
  ball.grasp.hold_s = 1.0;
  c.schedule = {wave, ball};
  return c;
}

}  // namespace

TEST(RigEngine, TicksAtOneKilohertzWithPoseAtTwoHundred) {
  RigEngine engine(short_schedule());
  std::uint64_t poses = 0;
  for (int i = 1; i <= 1000; ++i) {
    const RigTickOutput& out = engine.tick();
    EXPECT_EQ(out.device_ns, TimeNs(i) * kNsPerMs);
    EXPECT_EQ(out.human.seq, static_cast<std::uint32_t>(i - 1));
    EXPECT_EQ(out.robot.seq, out.human.seq);
    if (out.has_pose) ++poses;
  }
  EXPECT_EQ(poses, 200u);
}

TEST(RigEngine, TeleoperationCommandsPassTheCommandGuard) {
  RigEngine engine(short_schedule());
  const CommandGuardConfig limits;  // the guard's defaults: Wuji limits, 0.02 rad margin
  const double step = CommandGuardConfig::step_for_velocity(8.0, 1000.0);
  JointVector previous{};
  for (int i = 0; i < 6000; ++i) {
    const auto& out = engine.tick();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double q = out.command.position_rad[j];
      ASSERT_TRUE(std::isfinite(q));
      ASSERT_GE(q, limits.lower_rad[j] + limits.limit_margin_rad - 1e-12) << "joint " << j;
      ASSERT_LE(q, limits.upper_rad[j] - limits.limit_margin_rad + 1e-12) << "joint " << j;
      if (i > 0) {
        ASSERT_LE(std::abs(q - previous[j]), step + 1e-12) << "joint " << j << " tick " << i;
      }
    }
    previous = out.command.position_rad;
  }
  const GuardStatus status = engine.mirror_guard_status();
  EXPECT_EQ(status.state, GuardState::Tracking);
  EXPECT_EQ(status.counters.faults, 0u);
  EXPECT_GT(status.counters.submitted, 5000u);
}

TEST(RigEngine, WorksThroughTheScheduleAndMeasuresTheGap) {
  RigEngine engine(short_schedule());
  std::vector<SimObject> seen{engine.current_object()};
  for (int i = 0; i < 12000; ++i) {
    engine.tick();
    if (engine.current_object() != seen.back()) seen.push_back(engine.current_object());
  }
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen[0], SimObject::FreeSpace);
  EXPECT_EQ(seen[1], SimObject::RubberBall);
  EXPECT_EQ(seen[2], SimObject::FreeSpace);
  EXPECT_GE(engine.activity_count(), 3u);
  const auto& live = engine.live_discrepancy();
  EXPECT_GT(live.contact_ticks(SimObject::RubberBall), 500u);
  EXPECT_GT(live.contact_mean(SimObject::RubberBall), live.free_mean(SimObject::FreeSpace));
  EXPECT_EQ(engine.instability_count(), 0);
}

TEST(RigEngine, SameConfigSameStreams) {
  RigEngine a(short_schedule()), b(short_schedule());
  for (int i = 0; i < 3000; ++i) {
    const auto& x = a.tick();
    const auto& y = b.tick();
    ASSERT_EQ(x.human.angle_rad, y.human.angle_rad);
    ASSERT_EQ(x.robot.angle_rad, y.robot.angle_rad);
    ASSERT_EQ(x.pose.position_m, y.pose.position_m);
  }
}

TEST(RigEngine, ExternalDriveFollowsTargetsAndLimpDoesNot) {
  SimRigConfig c = short_schedule();
  c.drive = RobotDrive::External;
  RigEngine engine(c);
  JointVector target = relaxed_posture();
  const std::size_t pip = HandLayout::index(Finger::Middle, 2);
  target[pip] = 1.2;
  engine.set_hand_targets(target);
  WristPose arm = engine.arm_pose();
  arm.position_m[2] += 0.05;
  engine.set_arm_target(arm);
  const double z0 = engine.arm_pose().position_m[2];
  engine.tick();
  EXPECT_LT(engine.arm_pose().position_m[2] - z0, 0.01) << "the arm lags its target";
  for (int i = 0; i < 600; ++i) engine.tick();
  EXPECT_NEAR(engine.tick().state.position_rad[pip], 1.2, 0.02);
  EXPECT_NEAR(engine.arm_pose().position_m[2], arm.position_m[2], 0.002);
  engine.set_robot_servo_mode(HandSim::ServoMode::Limp);
  target[pip] = 0.2;
  engine.set_hand_targets(target);
  for (int i = 0; i < 300; ++i) engine.tick();
  EXPECT_GT(engine.tick().state.position_rad[pip], 0.6) << "a limp hand does not track";
}

TEST(SimRig, StreamsLiveAndStopsCleanly) {
  CountingSink sink;
  SimRig rig(short_schedule(), sink);
  EXPECT_EQ(rig.status().text, "stopped");
  rig.start();
  rig.start();  // idempotent
  ASSERT_TRUE(eventually([&] { return sink.poses.load() >= 40; }));
  EXPECT_TRUE(rig.running());
  EXPECT_NE(rig.status().level, StatusLevel::Error);
  EXPECT_TRUE(rig.hand().latest_state().has_value());
  EXPECT_TRUE(rig.arm().latest_pose().has_value());
  rig.stop();
  rig.stop();
  EXPECT_FALSE(rig.running());
  const auto human = sink.human.load();
  // Whole ticks: every stream got one sample per tick, the pose one per five.
  EXPECT_EQ(sink.robot.load(), human);
  EXPECT_EQ(sink.commands.load(), human);
  EXPECT_EQ(sink.states.load(), human);
  EXPECT_EQ(sink.poses.load(), human / 5);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(sink.human.load(), human) << "nothing arrives after stop";
  std::lock_guard lock(sink.mutex);
  ASSERT_FALSE(sink.events.empty());
  EXPECT_EQ(sink.events.front(), "sim: gesture open_close");
}

TEST(SimRig, DevicesStartAndStopTheirOwnStreams) {
  CountingSink sink;
  SimRig rig(short_schedule(), sink);
  EXPECT_EQ(rig.human_encoders().side(), EncoderSide::Human);
  EXPECT_EQ(rig.robot_encoders().side(), EncoderSide::Robot);
  rig.human_encoders().start();
  ASSERT_TRUE(eventually([&] { return sink.human.load() >= 50; }));
  EXPECT_EQ(sink.poses.load(), 0u) << "the pose device was never started";
  rig.wrist_pose().start();
  ASSERT_TRUE(eventually([&] { return sink.poses.load() >= 5; }));
  rig.wrist_pose().stop();
  const auto poses = sink.poses.load();
  const auto human = sink.human.load();
  ASSERT_TRUE(eventually([&] { return sink.human.load() >= human + 50; }));
  EXPECT_EQ(sink.poses.load(), poses);
  EXPECT_TRUE(rig.running());
  rig.human_encoders().stop();  // the last device: the physics thread ends
  ASSERT_TRUE(eventually([&] { return !rig.running(); }));
  rig.robot_encoders().start();  // and starts again on demand
  ASSERT_TRUE(eventually([&] { return sink.robot.load() >= 20; }));
  rig.stop();
}

TEST(SimRig, MirrorModeIgnoresExternalTargets) {
  CountingSink sink;
  SimRig rig(short_schedule(), sink);
  EXPECT_DOUBLE_EQ(rig.hand().control_rate_hz(), 1000.0);
  EXPECT_EQ(rig.hand().lower_limits_rad(), HandLayout::wuji().lower_limits());
  rig.hand().start();
  rig.hand().set_targets(relaxed_posture());
  EXPECT_EQ(rig.ignored_commands(), 1u);
  ASSERT_TRUE(eventually([&] { return rig.hand().latest_state().has_value(); }));
  EXPECT_NE(rig.hand().status().text.find("mirroring"), std::string::npos)
      << rig.hand().status().text;
  rig.hand().disable();
  EXPECT_FALSE(rig.hand().enabled());
  rig.hand().enable();
  EXPECT_TRUE(rig.hand().enabled());
  rig.stop();
}

TEST(SimRig, BadSceneIsAConfigError) {
  CountingSink sink;
  SimRigConfig c;
  c.scene = "/nonexistent/scene.xml";
  EXPECT_THROW(SimRig(c, sink), ConfigError);
}
