#pragma once
// The task scene's objects for the 3D hands view: the geoms of a task scene
// (free bodies, props, the wipe region, the table top), posed from a side's
// SceneSnapshot, in a frame upright like the world with its origin at that
// side's palm, where the view draws both hands (turned as that palm is).
// MuJoCo stays here; the view gets SceneShapes.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/rig_engine.hpp"
#include "widgets/exo/scene_props.hpp"

namespace seedumi::studio {

class StudioRig;

class TaskSceneShapes {
 public:
  // ConfigError when the scene cannot be loaded or has no palm.
  explicit TaskSceneShapes(const std::filesystem::path& scene);
  ~TaskSceneShapes();

  const std::filesystem::path& scene() const { return scene_; }
  std::size_t shape_count() const { return geoms_.size(); }
  // The objects where the snapshot has them; none when the snapshot carries no whole scene
  // state for this model (the calibration schedule, another scene).
  SceneProps shapes(const SceneSnapshot& snapshot) const;

 private:
  std::filesystem::path scene_;
  ModelPtr model_;
  DataPtr data_;
  int palm_body_ = -1;
  std::vector<int> geoms_;  // drawn: visible group-0 primitives not on the hand
};

// What the studio's 3D view shows of the rig now: on a task scene the objects of the recorded
// side's simulation (the operator's in a human demo, the robot's in teleoperation); nothing off
// the sim or on the calibration schedule. The scene is loaded again when the rig is rebuilt.
class StudioSceneProps {
 public:
  explicit StudioSceneProps(StudioRig& rig) : rig_(rig) {}
  SceneProps poll();

 private:
  StudioRig& rig_;
  std::unique_ptr<TaskSceneShapes> shapes_;
  std::string failed_scene_;  // a scene that did not load is not retried every frame
};

}  // namespace seedumi::studio
