#pragma once
// The parts of RealMan's JSON-over-TCP protocol (RM_API2 "JSON protocol",
// develop.realman-robotics.com) the arm driver speaks, as pure functions so
// they can be tested without a socket. Units on the wire are integers:
// positions in 0.001 mm, Euler angles in 0.001 rad, joint angles in 0.001 deg.
//
// From the vendor's JSON pages: movel {"command":"movel","pose":[...],"v",
// "r","trajectory_connect"} answered by {"command":"movel","receive_state":
// bool}; get_current_arm_state answered by {"state":"current_arm_state",
// "arm_state":{"joint":[...],"pose":[...],"err":int}}; movej_canfd
// {"command":"movej_canfd","joint":[...]}.
// Guesses, marked as such in docs/DRIVERS.md: movep_canfd carries "pose" and
// "follow" like movej_canfd and the C API's rm_movep_canfd_mode_t; Euler
// angles are fixed-axis X-Y-Z (R = Rz * Ry * Rx); every message ends in CRLF.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/samples/samples.hpp"

namespace seedumi::realman {

enum class MotionCommand : std::uint8_t {
  MovepCanfd = 0,  // "transparent transmission": no planning, for streaming targets
  Movel,           // planned straight-line motion, for slow, sparse targets
};

struct MotionSettings {
  MotionCommand command = MotionCommand::MovepCanfd;
  bool follow = false;     // movep_canfd: high-follow mode of the joint drivers
  int speed_percent = 20;  // movel: "v", 1..100
};

// [x, y, z] in 0.001 mm and [rx, ry, rz] in 0.001 rad.
std::array<std::int64_t, 6> pose_to_wire(const PoseSample& pose);
// Inverse of pose_to_wire, into position_m and orientation_wxyz.
void pose_from_wire(const std::array<std::int64_t, 6>& wire, PoseSample& pose);

std::array<double, 4> quaternion_from_euler_xyz(double rx, double ry, double rz);
std::array<double, 3> euler_xyz_from_quaternion(const std::array<double, 4>& wxyz);

// Each ends with CRLF.
std::string motion_message(const PoseSample& target, const MotionSettings& settings);
std::string arm_state_query();
const char* motion_command_name(MotionCommand command);

// What one incoming message said.
struct ArmReply {
  enum class Kind : std::uint8_t {
    ArmState = 0,  // current_arm_state: pose (and error code)
    CommandAck,    // {"command":..., "receive_state":...}
    Trajectory,    // current_trajectory_state
    Other,         // valid JSON this driver does not use
  };
  Kind kind = Kind::Other;
  std::string command;                      // CommandAck: the command answered
  bool accepted = true;                     // CommandAck / Trajectory
  std::array<std::int64_t, 6> pose_wire{};  // ArmState
  std::vector<std::int64_t> joint_wire;     // ArmState, 0.001 deg
  std::uint32_t error_code = 0;             // ArmState: "err" (or "arm_err"/"sys_err")
};
// FormatError with the reason when text is not JSON or an arm state lacks its pose.
ArmReply parse_reply(std::string_view text);

// RealMan system error codes (0x1001..0x5009) in words; "error 0x...." otherwise.
std::string system_error_text(std::uint32_t code);

// Splits a TCP byte stream into top-level JSON objects. The controller does
// not promise one object per segment or per line: objects are delimited by
// brace depth, outside string literals.
class JsonObjectSplitter {
 public:
  void feed(std::string_view bytes);
  std::optional<std::string> next();
  void clear();
  // Garbage between objects is skipped; an object longer than this is dropped.
  static constexpr std::size_t kMaxObjectBytes = 1 << 20;

 private:
  std::string buffer_;
  std::size_t scanned_ = 0;
  int depth_ = 0;
  bool in_string_ = false;
  bool escaped_ = false;
  std::size_t start_ = std::string::npos;
};

}  // namespace seedumi::realman
