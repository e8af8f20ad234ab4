#pragma once
// Motor babbling protocol (paper §4, M.1): the robot wears the exoskeleton and
// runs single-joint sweeps, coupled motions at varied speeds and a few
// self-contact-like poses; the recorded (command, encoder) pairs fit f_θ0.
//
// A protocol is a JSON file (resources/babbling/default.json, format in
// docs/MAPPING.md). generate_babbling() turns it into a 1 kHz joint command
// trajectory that is, by construction, inside the joint limits minus the
// command guard's margin and under the velocity limit at every tick.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/safety/command_guard.hpp"

namespace seedumi {

enum class BabblingSegmentType : std::uint8_t { Sweep = 0, Coupled, Pose, Hold };

struct BabblingSegment {
  BabblingSegmentType type = BabblingSegmentType::Hold;
  std::string name;                  // for logs and the per-sample segment label
  std::vector<std::size_t> joints;   // Sweep: joints swept one after the other
  std::vector<double> speeds_rad_s;  // Sweep / Coupled: peak speeds, drawn per move from the seed
  double coverage = 1.0;             // Sweep / Coupled: fraction of the safe range used
  double coupling = 0.7;             // Coupled: weight of the shared per-finger closure
  double duration_s = 0.0;           // Coupled / Hold
  JointVector pose_rad{};            // Pose: target of the joints in pose_set
  std::array<bool, kJointCount> pose_set{};  // Pose: joints not named stay at neutral
  double hold_s = 0.0;                       // Pose: time held at the target
  double speed_rad_s = 1.0;                  // Pose: approach speed
};

struct BabblingProtocol {
  std::string name = "babbling";
  std::uint64_t seed = 1;
  std::optional<double> duration_s;  // total length; absent: the segments' natural length
  double rate_hz = 1000.0;
  double max_velocity_rad_s = 2.0;
  double limit_margin_rad = 0.02;  // at least the guard's margin is always applied
  std::vector<BabblingSegment> segments;
};

// Parses a protocol; ConfigError naming `source` and the bad field, e.g.
// "default.json: segments[2].speeds_rad_s: expected a non-empty array of positive numbers".
BabblingProtocol parse_babbling_protocol(const std::string& json_text, const std::string& source);
// IoError if the file cannot be read.
BabblingProtocol load_babbling_protocol(const std::filesystem::path& file);

// The envelope every generated command stays in.
struct BabblingLimits {
  JointVector lower_rad{};
  JointVector upper_rad{};
  double max_velocity_rad_s = 0.0;
  double rate_hz = 1000.0;
  double max_step_rad() const { return max_velocity_rad_s / rate_hz; }
};
// Joint limits shrunk by max(guard margin, protocol margin); velocity
// min(protocol, guard step bound at the protocol rate).
BabblingLimits babbling_limits(const BabblingProtocol& protocol,
                               const CommandGuardConfig& guard = {});

struct BabblingTrajectory {
  double rate_hz = 1000.0;
  std::vector<JointVector> command_rad;  // sample i at t = i / rate_hz
  std::vector<std::uint16_t> segment;    // index into segment_names, per sample
  std::vector<std::string> segment_names;
  double duration_s() const { return static_cast<double>(command_rad.size()) / rate_hz; }
};

struct BabblingOverrides {
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
};
// Deterministic for a given protocol, overrides and limits. When duration_s is
// longer than the segments the protocol repeats (with fresh random draws);
// when shorter it is cut.
BabblingTrajectory generate_babbling(const BabblingProtocol& protocol, const BabblingLimits& limits,
                                     const BabblingOverrides& overrides = {});

// How far each joint moved over a run (max - min of its positions).
struct JointCoverage {
  JointVector range_rad{};
  std::vector<std::size_t> unmoved;  // joints whose range is below the threshold
};
JointCoverage joint_coverage(std::span<const JointVector> positions_rad, double min_range_rad);

// A babbling run in which some joint never moved: useless for calibration.
struct DegenerateRunError : Error {
  using Error::Error;
};
// Throws DegenerateRunError naming every joint that moved less than min_range_rad.
void require_all_joints_moved(std::span<const JointVector> positions_rad, double min_range_rad,
                              const std::string& what);

}  // namespace seedumi
