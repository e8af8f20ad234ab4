#pragma once
// The robot check (core/calibration/robot_check.hpp) on the sim rig's MuJoCo hand.
#include <cstddef>

#include "core/calibration/robot_check.hpp"

namespace seedumi {

// Opens a SimRobot at mid-range, wraps it in a HandPort and runs check_hand on it. Never
// throws: a robot that cannot be opened is a result with a problem.
RobotCheckResult check_sim_robot(std::size_t ticks = 300);

}  // namespace seedumi
