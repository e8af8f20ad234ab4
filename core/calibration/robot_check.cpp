#include "core/calibration/robot_check.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

#include "core/hand/hand_layout.hpp"

namespace seedumi {
namespace {

constexpr double kTestMoveRad = 0.2;  // 50 ticks at the step bound: the move must be spread out
constexpr double kMinFollowRad = 0.05;
constexpr std::size_t kTicksPerCommand = 10;  // a 100 Hz source at the 1 kHz tick

std::optional<JointVector> measured(const HandPort& port) {
  const std::optional<JointStateSample> s = port.latest_state();
  if (!s) return std::nullopt;
  return s->position_rad;
}

// Runs the move and records every sent step; returns the test joint's start position.
void run_move(GuardedHand& guarded, HandPort& port, const std::function<void(TimeNs)>& advance,
              std::size_t ticks, std::size_t joint, RobotCheckResult& r) {
  JointVector target = *measured(port);
  target[joint] += kTestMoveRad;
  std::optional<JointVector> previous;
  for (std::size_t i = 0; i < ticks; ++i) {
    const TimeNs now_ns = TimeNs(i + 1) * kNsPerMs;
    if (i % kTicksPerCommand == 0) guarded.submit(target, now_ns);
    const GuardOutput out = guarded.tick(now_ns);
    if (out.send()) {
      ++r.ticks_sent;
      if (previous)
        for (std::size_t j = 0; j < kJointCount; ++j)
          r.max_step_rad = std::max(r.max_step_rad, std::abs(out.command_rad[j] - (*previous)[j]));
      previous = out.command_rad;
    }
    if (advance) advance(now_ns);
    ++r.ticks;
  }
}

void judge(RobotCheckResult& r) {
  if (r.ticks_sent == 0) {
    r.problem = "the guard armed but sent no command";
  } else if (r.max_step_rad > r.step_bound_rad + 1e-9) {
    r.problem = "a command step exceeded the guard's bound";
  } else if (r.moved_rad < kMinFollowRad) {
    r.problem = "the robot did not follow the guarded command (index_mcp_flex moved " +
                std::to_string(r.moved_rad) + " rad of 0.2)";
  } else {
    r.ok = true;
  }
}

}  // namespace

RobotCheckResult check_hand(HandPort& port, const std::function<void(TimeNs)>& advance,
                            std::size_t ticks, const CommandGuardConfig& guard_config) {
  RobotCheckResult r;
  try {
    r.step_bound_rad = guard_config.max_step_rad_per_tick;
    if (!measured(port)) {
      r.problem = "the hand reports no joint state";
      return r;
    }
    GuardedHand guarded(port, guard_config);
    const ArmResult armed = guarded.arm();
    r.arm_result = std::string(arm_result_name(armed));
    if (armed != ArmResult::Armed) {
      r.problem = "the command guard did not arm: " + r.arm_result + " (" +
                  format_guard_status(guarded.status()) + ")";
      return r;
    }
    const std::size_t joint = *HandLayout::wuji().index_of("index_mcp_flex");
    const double start_rad = (*measured(port))[joint];
    run_move(guarded, port, advance, ticks, joint, r);
    r.moved_rad = (*measured(port))[joint] - start_rad;
    r.guard_status = format_guard_status(guarded.status());
    guarded.disarm();
    judge(r);
  } catch (const std::exception& e) {
    r.problem = std::string("the robot check failed: ") + e.what();
  }
  return r;
}

}  // namespace seedumi
