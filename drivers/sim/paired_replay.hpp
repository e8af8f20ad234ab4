#pragma once
// Calibration-style experiments on the offline rig, and the numbers that
// show the effect the mapping corrects:
//  - paired replay: the human performs a grasp intent on a fixed object, the
//    robot then replays the human-side encoder trace through the ideal
//    free-space mapping (the robot unit's own static inverse, what motor
//    babbling recovers), and the two encoder traces are compared;
//  - command deflection: the same command trajectory in free space and
//    against an object, robot side only: how far the object pushes the
//    robot off its command.
#include <array>
#include <cstdint>
#include <vector>

#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {

enum class ReplayMapping : std::uint8_t {
  RobotUnitInverse = 0,  // q = robot_unit.static_inverse(e_h): a perfect babbling-only mapping f0
  NominalInverse,        // q = nominal_inverse(e_h): the design linkage, no unit calibration
};

struct ReplayStep {
  double t_s = 0.0;
  MotionPhase phase = MotionPhase::Rest;
  JointVector human_encoder_rad{};
  JointVector human_position_rad{};
  JointVector human_effort_nm{};
  JointVector command_rad{};
  JointVector robot_encoder_rad{};
  JointVector robot_position_rad{};
  JointVector robot_effort_nm{};
  std::array<bool, kJointCount> robot_effort_limited{};
  std::array<bool, kJointCount> human_joint_loaded{};
  std::array<bool, kJointCount> robot_joint_loaded{};
  bool human_contact = false;
  bool robot_contact = false;
};

struct PairedEpisode {
  SimObject object = SimObject::FreeSpace;
  GraspType grasp = GraspType::Power;
  std::vector<ReplayStep> steps;
};

PairedEpisode paired_replay(SimHuman& human, SimRobot& robot, const GraspIntent& intent,
                            SimObject object, std::uint64_t seed,
                            ReplayMapping mapping = ReplayMapping::RobotUnitInverse);

// Over the settled part of the hold phase (its last 70 %) and the grasp's
// closing joints: |e_r - e_h|.
struct DiscrepancyStats {
  SimObject object = SimObject::FreeSpace;
  double hold_mean_abs_rad = 0.0;        // mean over time and closing joints
  double hold_max_joint_rad = 0.0;       // the worst closing joint's hold mean
  double episode_rms_rad = 0.0;          // whole episode, closing joints
  double human_contact_fraction = 0.0;   // of the hold window, human side in contact
  std::size_t effort_capped_joints = 0;  // robot joints at the effort limit for most of the hold
  JointVector per_joint_hold_mean_rad{};
};
DiscrepancyStats discrepancy(const PairedEpisode& episode);

struct DeflectionResult {
  SimObject object = SimObject::FreeSpace;
  double squeeze = 1.0;
  double free_mean_rad = 0.0;     // |command - position| in free space, hold, closing joints
  double contact_mean_rad = 0.0;  // the same against the object
  double contact_max_joint_rad = 0.0;
  double encoder_shift_rad = 0.0;  // mean |e_r(object) - e_r(free)| over the same window
  double mean_contact_torque_nm = 0.0;
  std::size_t effort_capped_joints = 0;
  std::size_t loaded_joints = 0;
  double simulated_s = 0.0;  // physics time of both runs
};
// The clean (tremor-free) command of the object's grasp at the given squeeze.
DeflectionResult command_deflection(SimRobot& robot, SimObject object, double squeeze,
                                    std::uint64_t seed);

}  // namespace seedumi
