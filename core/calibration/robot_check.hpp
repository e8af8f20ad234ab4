#pragma once
// The calibration wizard's first step: before any babbling, prove on the rig's robot that the
// command guard arms from the hand's measured position and moves it at no more than its step
// bound. Written against HandPort, so the sim robot, a real hand and a test fake run the same
// check; the caller advances its device by one 1 ms tick between commands.
#include <cstddef>
#include <functional>
#include <string>

#include "core/safety/guarded_hand.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

struct RobotCheckResult {
  bool ok = false;
  std::string scene;           // what was checked (the sim's scene file, a device name)
  std::string arm_result;      // "armed", ...
  std::size_t ticks = 0;       // 1 ms control ticks run
  std::size_t ticks_sent = 0;  // ticks at which the guard sent a command
  double max_step_rad = 0.0;   // largest change of any joint between two sent commands
  double step_bound_rad = 0.0;
  double moved_rad = 0.0;    // how far the test joint followed the target
  std::string guard_status;  // format_guard_status() after the run
  std::string problem;       // why ok is false (empty when ok)
};

// Arms a GuardedHand over `port`, asks for a 0.2 rad move of index_mcp_flex from a 100 Hz
// source and runs `ticks` control ticks, calling advance(now) after each. Never throws: a
// failure is a result with a problem.
RobotCheckResult check_hand(HandPort& port, const std::function<void(TimeNs)>& advance,
                            std::size_t ticks = 300, const CommandGuardConfig& guard_config = {});

}  // namespace seedumi
