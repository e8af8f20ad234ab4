#pragma once
// Configuration of the simulated rig, from code or from a JSON file:
//   {
//     "rig": "sim",
//     "scene": "../resources/sim/scene.xml",   (relative to the config file)
//     "seed": 1, "human_exo_seed": 1, "robot_exo_seed": 2,
//     "robot_drive": "mirror_human" | "external",
//     "mirror_latency_ms": 10,
//     "pose_rate_hz": 200,
//     "schedule": [ {"object": "rubber_ball", "squeeze": 1.0},
//                   {"object": "rigid_block", "grasp": "tripod_precision", "hold_s": 2.0},
//                   {"gesture": "finger_wave", "duration_s": 3.0} ],
//     "t265": {"position_noise_m": 0.0004, "drift_velocity_m_per_s": 0.0002},
//     "arm": {"time_constant_s": 0.08, "delay_s": 0.02},
//     "latency": {"hand_transport_delay_ms": 2, "servo_delay_ms": 3}
//   }
// Every key is optional; unknown keys and wrong types are errors that name
// the file and the key.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/wrist.hpp"

namespace seedumi {

// Who commands the robot hand in the live rig: the built-in teleoperation
// through the ideal mapping (the robot follows the operator), or the
// RobotHand / RobotArm interfaces (replay, the studio, a policy).
enum class RobotDrive : std::uint8_t { MirrorHuman = 0, External };

struct RigActivity {
  enum class Kind : std::uint8_t { Grasp = 0, Gesture };
  Kind kind = Kind::Grasp;
  SimObject object = SimObject::FreeSpace;  // grasps: the object; gestures: free space
  GraspIntent grasp;
  GestureIntent gesture;
};

// Dead time on the path of external hand commands (RobotDrive::External;
// docs/TELEOP.md): the host -> hand link (applied by SimRig to each
// set_targets call, on the wall clock) and the hand controller's own delay
// before a new set-point acts (applied by RigEngine, in 1 ms ticks). The
// defaults are this project's assumption for a USB-attached Wuji-like hand,
// not vendor figures; set both to 0 for the rig's behaviour before latency
// was modelled.
struct SimLatencyParams {
  double hand_transport_delay_ms = 2.0;
  double servo_delay_ms = 3.0;
};

struct SimRigConfig {
  std::filesystem::path scene = default_scene_path();
  std::uint64_t seed = 1;
  std::uint64_t human_exo_seed = kDefaultHumanExoSeed;
  std::uint64_t robot_exo_seed = kDefaultRobotExoSeed;
  RobotDrive drive = RobotDrive::MirrorHuman;
  double mirror_latency_ms = 10.0;
  double pose_rate_hz = 200.0;
  std::vector<RigActivity> schedule;  // empty: default_schedule()
  T265Params t265;
  ArmParams arm;
  SimLatencyParams latency;
  // Set when the config file is a task file (resources/sim/tasks/): the live
  // rig then runs that task (RigEngine) instead of the calibration schedule.
  std::optional<std::filesystem::path> task_file;
};

// A gesture, then each calibration object with its own grasp, then another gesture.
std::vector<RigActivity> default_schedule();
RigActivity grasp_activity(SimObject object);
RigActivity gesture_activity(Gesture gesture);

SimRigConfig load_sim_rig_config(const std::filesystem::path& path);
SimRigConfig parse_sim_rig_config(std::string_view json_text,
                                  const std::filesystem::path& path_for_messages);

}  // namespace seedumi
