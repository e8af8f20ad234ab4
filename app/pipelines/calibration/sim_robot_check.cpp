#include "app/pipelines/calibration/sim_robot_check.hpp"

#include <exception>
#include <optional>

#include "core/hand/hand_layout.hpp"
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
    SimRobot robot(config);
    // Start from the middle of every joint's range: away from the limits the guard keeps clear of.
    const HandLayout& hand = HandLayout::wuji();
    JointVector q0{};
    for (std::size_t j = 0; j < kJointCount; ++j)
      q0[j] = 0.5 * (hand.joint(j).limits.lower_rad + hand.joint(j).limits.upper_rad);
    robot.set_object(SimObject::FreeSpace, q0);
    robot.step(q0);
    SimRobotPort port(robot);
    r = check_hand(
        port, [&port](TimeNs now_ns) { port.step(now_ns); }, ticks);
    r.scene = config.scene.string();
  } catch (const std::exception& e) {
    r.problem = std::string("cannot open the robot: ") + e.what();
  }
  return r;
}

}  // namespace seedumi
