#pragma once
// The wizard's first page: before any babbling, open the rig's robot (the
// MuJoCo hand on the sim rig) and prove the command guard arms from its
// measured position and moves it at no more than its step bound. Qt-free.
#include <cstddef>
#include <string>

namespace seedumi {

struct RobotCheckResult {
  bool ok = false;
  std::string scene;           // the robot's scene file
  std::string arm_result;      // "armed", ...
  std::size_t ticks = 0;       // 1 ms control ticks run
  std::size_t ticks_sent = 0;  // ticks at which the guard sent a command
  double max_step_rad = 0.0;   // largest change of any joint between two sent commands
  double step_bound_rad = 0.0;
  double moved_rad = 0.0;    // how far the test joint followed the target
  std::string guard_status;  // format_guard_status() after the run
  std::string problem;       // why ok is false (empty when ok)
};

// Opens a SimRobot, arms a GuardedHand over it, asks for a small move of one joint and runs
// `ticks` control ticks. Never throws: a failure to open the robot is a result with a problem.
RobotCheckResult check_sim_robot(std::size_t ticks = 300);

}  // namespace seedumi
