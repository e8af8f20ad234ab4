#include "widgets/mapping/robot_check.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

#include "core/safety/guarded_hand.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {
namespace {

// The guard's view of the offline SimRobot: targets are applied at the next physics step.
class SimRobotPort final : public HandPort {
 public:
  explicit SimRobotPort(SimRobot& robot) : robot_(robot), target_rad_(robot.last().position_rad) {}
  void enable() override { enabled_ = true; }
  void disable() override { enabled_ = false; }
  void set_targets(const JointVector& position_rad) override { target_rad_ = position_rad; }
  std::optional<JointStateSample> latest_state() const override {
    JointStateSample s;
    s.t.host_ns = t_ns_;
    s.position_rad = robot_.last().position_rad;
    s.effort_nm = robot_.last().effort_nm;
    return s;
  }
  std::uint32_t fault_bits() const override { return 0; }
  // One 1 ms physics step toward the target while enabled (a disabled hand holds still here).
  void step(TimeNs now_ns) {
    t_ns_ = now_ns;
    if (enabled_) robot_.step(target_rad_);
  }
  bool enabled() const { return enabled_; }

 private:
  SimRobot& robot_;
  JointVector target_rad_{};
  bool enabled_ = false;
  TimeNs t_ns_ = 0;
};

}  // namespace

RobotCheckResult check_sim_robot(std::size_t ticks) {
  RobotCheckResult r;
  try {
    SimRobotConfig config;
    r.scene = config.scene.string();
    SimRobot robot(config);
    // Start from the middle of every joint's range: away from the limits the guard keeps clear of.
    const HandLayout& hand = HandLayout::wuji();
    JointVector q0{};
    for (std::size_t j = 0; j < kJointCount; ++j)
      q0[j] = 0.5 * (hand.joint(j).limits.lower_rad + hand.joint(j).limits.upper_rad);
    robot.set_object(SimObject::FreeSpace, q0);
    robot.step(q0);
    SimRobotPort port(robot);
    CommandGuardConfig guard_config;
    r.step_bound_rad = guard_config.max_step_rad_per_tick;
    GuardedHand guarded(port, guard_config);
    const ArmResult armed = guarded.arm();
    r.arm_result = std::string(arm_result_name(armed));
    if (armed != ArmResult::Armed) {
      r.problem = "the command guard did not arm: " + r.arm_result + " (" +
                  format_guard_status(guarded.status()) + ")";
      return r;
    }
    const std::size_t test_joint = *hand.index_of("index_mcp_flex");
    const double start_rad = robot.last().position_rad[test_joint];
    JointVector target = robot.last().position_rad;
    target[test_joint] += 0.2;  // 50 ticks at the step bound: the move must be spread out
    std::optional<JointVector> previous;
    for (std::size_t i = 0; i < ticks; ++i) {
      const TimeNs now_ns = TimeNs(i + 1) * kNsPerMs;
      if (i % 10 == 0) guarded.submit(target, now_ns);  // a 100 Hz source
      const GuardOutput out = guarded.tick(now_ns);
      if (out.send()) {
        ++r.ticks_sent;
        if (previous)
          for (std::size_t j = 0; j < kJointCount; ++j)
            r.max_step_rad =
                std::max(r.max_step_rad, std::abs(out.command_rad[j] - (*previous)[j]));
        previous = out.command_rad;
      }
      port.step(now_ns);
      ++r.ticks;
    }
    r.moved_rad = robot.last().position_rad[test_joint] - start_rad;
    r.guard_status = format_guard_status(guarded.status());
    guarded.disarm();
    if (r.ticks_sent == 0) {
      r.problem = "the guard armed but sent no command";
    } else if (r.max_step_rad > r.step_bound_rad + 1e-9) {
      r.problem = "a command step exceeded the guard's bound";
    } else if (r.moved_rad < 0.05) {
      r.problem = "the robot did not follow the guarded command (index_mcp_flex moved " +
                  std::to_string(r.moved_rad) + " rad of 0.2)";
    } else {
      r.ok = true;
    }
  } catch (const std::exception& e) {
    r.problem = std::string("cannot open the robot: ") + e.what();
  }
  return r;
}

}  // namespace seedumi
