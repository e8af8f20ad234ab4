#pragma once
// Loading the rig's MuJoCo scene, with every failure turned into a ConfigError
// that names the file and carries MuJoCo's own message (never a crash or a
// wait on stdin), and the indices the simulation needs, found by name.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "drivers/sim/sim_objects.hpp"

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

namespace seedumi {

// Routes MuJoCo's fatal errors into C++ exceptions and its warnings away
// from stderr. Idempotent; every loader calls it first.
void install_mujoco_handlers();

// Where the generated resources live: $SEEDUMI_RESOURCES if set, else the
// source tree's resources/ folder (compiled in).
std::filesystem::path default_resources_dir();
std::filesystem::path default_scene_path();  // resources/sim/scene.xml

struct ModelDeleter {
  void operator()(mjModel* m) const;
};
struct DataDeleter {
  void operator()(mjData* d) const;
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF or URDF file. Throws ConfigError("<path>: <MuJoCo's message>").
// An MJCF scene with the comment kObjectsMarker in its worldbody is a
// template: the objects of <its folder>/objects/*.json are put there first
// (object_catalog.hpp), so the calibration scene is generated at load time.
ModelPtr load_mujoco_model(const std::filesystem::path& path);
inline constexpr std::string_view kObjectsMarker = "<!-- seedumi:objects -->";
// The MJCF text a scene file compiles from (the template expanded).
std::string scene_mjcf(const std::filesystem::path& path);

// Indices of the rig scene, checked: every HandLayout joint has a hinge and a
// position actuator of the same name, every object (a site grasp_<name> beside
// a geom <name>) and the free-space site grasp_free exist (a task scene has no
// objects: every object stands for free space there), the hand sits on a
// mocap mount, and the fisheye_mount site is there.
struct SceneIndex {
  std::array<int, kJointCount> qpos_adr{};
  std::array<int, kJointCount> dof_adr{};
  std::array<int, kJointCount> actuator{};
  std::array<int, kJointCount> joint_id{};
  struct ObjectEntry {
    SimObject object;
    int geom = -1;
    int grasp_site = -1;
  };
  std::vector<ObjectEntry> objects;  // the scene's objects, in model order
  int free_site = -1;
  // -1: free space, an object the scene lacks, or a task scene.
  int object_geom(const SimObject& object) const;
  // The free-space site for free space and in a task scene; ConfigError for
  // an object a calibration scene lacks.
  int grasp_site(const SimObject& object) const;
  bool task_scene() const { return objects.empty(); }
  int mocap = -1;
  // The hand's root body: the palm. In a task scene it is a free body held to
  // the mocap 'hand_mount' by a soft weld (so it has a velocity and its
  // friction can drag what it presses on); hand_float_qpos / _dof are then
  // its free joint's addresses, else -1 (the palm rides the mocap directly).
  int palm_body = -1;
  int hand_float_qpos = -1;
  int hand_float_dof = -1;
  int fisheye_site = -1;
  // Per body: the finger it belongs to (-1: palm or not on the hand) and the
  // deepest hand joint (HandLayout index) that moves it (-1: none).
  std::vector<int> body_finger;
  std::vector<int> body_joint;
};
SceneIndex index_scene(const mjModel& model, const std::filesystem::path& path_for_messages);

// One mjModel + mjData with their index: the unit every simulated hand owns.
struct LoadedScene {
  std::filesystem::path path;
  ModelPtr model;
  DataPtr data;
  SceneIndex index;
};
LoadedScene load_scene(const std::filesystem::path& path);

}  // namespace seedumi
