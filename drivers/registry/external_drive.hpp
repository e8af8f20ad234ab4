#pragma once
// Who commands the robot on a rig built for teleoperation or a live rollout: the program, through
// the RobotHand / RobotArm interfaces. A real rig's hand and arm always are; the sim rig's robot
// mirrors the simulated operator unless its robot_drive is "external", which this sets on every
// "sim" role (with the link and servo delays asked for). Shared by `seedumi teleop` and the
// operator-paced `seedumi eval run --rig`.
#include <optional>

#include "drivers/rig/rig_config.hpp"
#include "drivers/sim/sim_rig_config.hpp"

namespace seedumi {

struct ExternalDriveOptions {
  double transport_delay_ms = -1.0;  // < 0: the rig's own setting
  double servo_delay_ms = -1.0;
};

// Returns the delays the sim hand will apply (nullopt: the rig has no sim hand).
std::optional<SimLatencyParams> drive_robot_externally(RigConfig& config,
                                                       const ExternalDriveOptions& options = {});

}  // namespace seedumi
