// The SimRig's devices: thin adapters from the driver interfaces to the rig.
#include "drivers/sim/sim_rig.hpp"

namespace seedumi {
namespace {

using Stream = SimRig::Stream;

// What every adapter shares: a name, its stream, start/stop and status.
template <class Interface>
class Adapter : public Interface, public SimRigDevice {
 public:
  Adapter(SimRig& rig, Stream stream, std::string name)
      : rig_(rig), stream_(stream), name_(std::move(name)) {}
  ~Adapter() override = default;
  std::string name() const override { return name_; }
  void start() override { rig_.start_stream(stream_); }
  void stop() override { rig_.stop_stream(stream_); }
  SimRig& sim_rig() const override { return rig_; }
  DeviceStatus status() const override {
    if (!rig_.stream_on(stream_)) return {StatusLevel::Ok, "stopped"};
    return rig_.status();
  }

 protected:
  SimRig& rig_;
  Stream stream_;
  std::string name_;
};

class SimEncoders final : public Adapter<EncoderSource> {
 public:
  SimEncoders(SimRig& rig, EncoderSide side)
      : Adapter(rig, side == EncoderSide::Human ? Stream::HumanEncoders : Stream::RobotEncoders,
                side == EncoderSide::Human ? "sim human exoskeleton" : "sim robot exoskeleton"),
        side_(side) {}
  EncoderSide side() const override { return side_; }

 private:
  EncoderSide side_;
};

class SimHand final : public Adapter<RobotHand> {
 public:
  explicit SimHand(SimRig& rig) : Adapter(rig, Stream::Hand, "sim robot hand") {}
  void enable() override { rig_.set_hand_servo_mode(HandSim::ServoMode::Active); }
  void disable() override { rig_.set_hand_servo_mode(HandSim::ServoMode::Limp); }
  bool enabled() const override { return rig_.hand_enabled(); }
  void set_targets(const JointVector& position_rad) override { rig_.command_hand(position_rad); }
  std::optional<JointStateSample> latest_state() const override {
    return rig_.latest_joint_state();
  }
  JointVector lower_limits_rad() const override { return HandLayout::wuji().lower_limits(); }
  JointVector upper_limits_rad() const override { return HandLayout::wuji().upper_limits(); }
  std::uint32_t fault_bits() const override { return static_cast<std::uint32_t>(HandFault::None); }
  double control_rate_hz() const override { return 1000.0; }
  DeviceStatus status() const override {
    DeviceStatus s = Adapter::status();
    if (s.level == StatusLevel::Ok && rig_.running() &&
        rig_.config().drive == RobotDrive::MirrorHuman) {
      s.text += "; mirroring the operator (targets ignored)";
    }
    return s;
  }
};

class SimPose final : public Adapter<PoseSource> {
 public:
  explicit SimPose(SimRig& rig) : Adapter(rig, Stream::Pose, "sim T265 wrist pose") {}
};

class SimArm final : public Adapter<RobotArm> {
 public:
  explicit SimArm(SimRig& rig) : Adapter(rig, Stream::Arm, "sim arm") {}
  void set_pose_target(const PoseSample& target) override { rig_.command_arm(target); }
  std::optional<PoseSample> latest_pose() const override { return rig_.latest_arm_pose(); }
};

}  // namespace

void SimRigDevices::create(SimRig& rig) {
  rig.human_device_ = std::make_unique<SimEncoders>(rig, EncoderSide::Human);
  rig.robot_device_ = std::make_unique<SimEncoders>(rig, EncoderSide::Robot);
  rig.hand_device_ = std::make_unique<SimHand>(rig);
  rig.pose_device_ = std::make_unique<SimPose>(rig);
  rig.arm_device_ = std::make_unique<SimArm>(rig);
}

}  // namespace seedumi
