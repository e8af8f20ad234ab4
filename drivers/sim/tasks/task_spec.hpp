#pragma once
// A task of the simulated rig, from its data file (resources/sim/tasks/<name>.json):
// the task scene, which bodies are randomised within which ranges, how the
// virtual operator varies from demo to demo, and the success parameters of
// the task's detector. The same file is a sim rig config (its "rig", "scene"
// and "seed" keys are read by load_sim_rig_config), so a rig file can name it
// as the human_encoders config (resources/rigs/sim-task-<name>.json).
//   {
//     "rig": "sim", "scene": "../task-spray.xml",
//     "task": {
//       "name": "spray", "kind": "spray", "catalog_task": "air_freshener_spray",
//       "object": "", "duration_s": 7.5,
//       "randomise": [ {"body": "spray_can", "center_m": [0.45, 0.0],
//                       "half_range_m": [0.03, 0.03], "yaw_half_range_rad": 0.25} ],
//       "operator": { "squeeze_mean": 1.0, ... },
//       "success": { "press_depth_m": 0.003, ... }
//     }
//   }
// Unknown keys and out-of-range numbers are errors that name the file and the key.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"

namespace seedumi {

// Spray: contact load (a thumb press against finger support). Ball: timing
// (grasp, lift, release into a basket). Wipe: sustained contact (cover a
// table region with a pad).
enum class TaskKind : std::uint8_t { Spray = 0, Ball, Wipe };
std::string_view task_kind_name(TaskKind kind);
std::optional<TaskKind> task_kind_from_name(std::string_view name);

// A body whose start pose is drawn uniformly from centre +- half range (x, y
// on the table, yaw about the vertical). Free bodies and mocap bodies both.
struct BodyRange {
  std::string body;
  std::array<double, 2> center_m{};
  std::array<double, 2> half_range_m{};
  double yaw_half_range_rad = 0.0;
};

struct TaskSpec {
  std::string name;  // what `seedumi collect --task` takes
  TaskKind kind = TaskKind::Spray;
  std::string catalog_task;  // the catalog's task name
  std::string object;        // the catalog's object name, empty: none
  std::filesystem::path file;
  std::filesystem::path scene;
  double duration_s = 8.0;  // the episode: the operator's script, then the scene settles
  std::vector<BodyRange> randomise;
  // The grasp: the body the operator grasps, the grasp type (grasp_intent.hpp's
  // names), where the palm goes in that body's yaw frame, its orientation there,
  // and how far back along the palm normal the approach starts.
  std::string grasp_body;
  std::string grasp_type = "power";
  std::array<double, 3> palm_offset_m{};
  std::array<double, 4> palm_quat_wxyz{1.0, 0.0, 0.0, 0.0};
  double approach_m = 0.07;
  // The task's own grasp (HandLayout order, rad), solved for this object; when
  // absent the grasp type's calibration postures are used (task_grasp.hpp).
  std::optional<JointVector> contact_posture_rad;
  std::optional<JointVector> closure_rad;
  // Operator variation and success parameters by name (each kind reads its
  // own; task_spec.cpp lists the allowed names, their defaults and ranges).
  std::map<std::string, double> operator_params;
  std::map<std::string, double> success_params;

  double op(const std::string& key) const { return operator_params.at(key); }
  double success(const std::string& key) const { return success_params.at(key); }
};

TaskSpec load_task_spec(const std::filesystem::path& path);
TaskSpec parse_task_spec(std::string_view json_text, const std::filesystem::path& path);

// resources/sim/tasks/<name>.json under the default resources folder.
std::filesystem::path default_task_file(std::string_view name);

}  // namespace seedumi
