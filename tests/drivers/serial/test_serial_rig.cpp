// The "serial" driver through a rig config: parameters are checked with
// clear errors, and a configured board on a pty delivers samples for its role.
#include <gtest/gtest.h>

#include <atomic>

#include "core/errors.hpp"
#include "core/protocol/encoder_frame.hpp"
#include "drivers/rig/rig_factory.hpp"
#include "drivers/serial/serial_rig.hpp"
#include "tests/drivers/serial/pty_board.hpp"

using namespace seedumi;
using seedumi::testing::PtyBoard;
using seedumi::testing::wait_until;

namespace {

class CountingSink : public SampleSink {
 public:
  void on_encoders(EncoderSide side, const EncoderSample&) override {
    (side == EncoderSide::Robot ? robot : human).fetch_add(1);
  }
  void on_command(const JointCommandSample&) override {}
  void on_joint_state(const JointStateSample&) override {}
  void on_pose(const PoseSample&) override {}
  void on_frame(const FrameSample&) override {}
  void on_event(const EventSample&) override {}
  std::atomic<int> human{0};
  std::atomic<int> robot{0};
};

RigConfig config_with(const std::string& role_json) {
  return parse_rig_config(
      R"({"format": "seedumi-rig", "version": 1, "name": "t", "roles": {)" + role_json + "}}",
      "test.json");
}

}  // namespace

TEST(SerialRig, MissingPortIsAClearError) {
  RigFactory factory;
  register_serial_drivers(factory);
  CountingSink sink;
  try {
    factory.build(config_with(R"("human_encoders": {"driver": "serial"})"), sink);
    FAIL() << "a serial role without port or serial number must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("port"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      factory.build(config_with(R"("robot_hand": {"driver": "serial", "port": "/x"})"), sink),
      ConfigError);
}

TEST(SerialRig, ConfiguredBoardDeliversSamplesForItsRole) {
  PtyBoard board;
  RigFactory factory;
  register_serial_drivers(factory);
  CountingSink sink;
  Rig rig = factory.build(config_with(R"("robot_encoders": {"driver": "serial", "port": ")" +
                                      board.slave_name() + "\"}"),
                          sink);
  ASSERT_NE(rig.encoders(EncoderSide::Robot), nullptr);
  EXPECT_EQ(rig.encoders(EncoderSide::Robot)->side(), EncoderSide::Robot);
  rig.start();
  EncoderFrame frame;
  bool delivered = wait_until([&] {
    const auto bytes = encode_frame(frame);
    board.write_all(bytes);
    ++frame.seq;
    frame.device_time_us += 1000;
    return sink.robot.load() >= 50;
  });
  rig.stop();
  EXPECT_TRUE(delivered) << "no samples arrived through the rig";
  EXPECT_EQ(sink.human.load(), 0);
}
