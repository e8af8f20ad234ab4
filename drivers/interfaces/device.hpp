#pragma once
// The narrow interfaces every device driver implements. A driver owns its
// thread(s), stamps every sample (device time where the device has a clock,
// host receive time always), delivers samples to the SampleSink it was built
// with, and reports a status the operator can read. It never reaches into
// the GUI. The simulated rig is a set of drivers like any other.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "core/safety/hand_port.hpp"
#include "core/stream/sample_sink.hpp"

namespace seedumi {

enum class StatusLevel : std::uint8_t { Ok = 0, Warning, Error };

struct DeviceStatus {
  StatusLevel level = StatusLevel::Ok;
  std::string
      text;  // in words, for the operator: "connected, 1000 Hz", "unplugged, retrying in 2 s"
};

class Device {
 public:
  virtual ~Device() = default;
  virtual std::string name() const = 0;
  virtual void start() = 0;  // starts the driver's thread(s); idempotent
  virtual void stop() = 0;   // joins them; idempotent; called by the destructor of implementations
  virtual DeviceStatus status() const = 0;
};

// One exoskeleton unit (human-worn or robot-worn): 20 encoder angles.
class EncoderSource : public Device {
 public:
  virtual EncoderSide side() const = 0;
};

// 6-DoF wrist pose (T265-like).
class PoseSource : public Device {};

// Kannala-Brandt (cv::fisheye) intrinsics of a fisheye camera.
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 4> k{};  // k1..k4
  double fov_deg = 0;
};

class Camera : public Device {
 public:
  virtual CameraIntrinsics intrinsics() const = 0;
};

// Hand fault codes, latched by the driver until cleared by the operator.
enum class HandFault : std::uint32_t {
  None = 0,
  OverCurrent = 1u << 0,
  OverTemperature = 1u << 1,
  CommunicationLost = 1u << 2,
  LimitViolation = 1u << 3,
  EmergencyStop = 1u << 4,
};

// A position-controlled 20-joint hand (Wuji-like realtime controller, 1 kHz).
// Commands must reach it through the CommandGuard (core/safety): a RobotHand
// is a HandPort (enable, disable, set_targets, latest_state, fault_bits with
// HandFault bits), so GuardedHand wraps any driver directly.
class RobotHand : public Device, public HandPort {
 public:
  virtual bool enabled() const = 0;
  virtual JointVector lower_limits_rad() const = 0;
  virtual JointVector upper_limits_rad() const = 0;
  virtual double control_rate_hz() const = 0;
};

// The arm carrying the hand: follows a wrist pose target.
class RobotArm : public Device {
 public:
  virtual void set_pose_target(const PoseSample& target) = 0;
  virtual std::optional<PoseSample> latest_pose() const = 0;
};

}  // namespace seedumi
