#include "app/studio/task_scene_props.hpp"

#include <iostream>

#include <mujoco/mujoco.h>

#include "app/studio/studio_rig.hpp"
#include "core/errors.hpp"

namespace seedumi::studio {
namespace {

model::RigidTransform pose_of(const mjtNum* pos, const mjtNum* mat) {
  model::RigidTransform t;
  for (int k = 0; k < 9; ++k) t.rotation[std::size_t(k)] = mat[k];  // both row-major
  for (int k = 0; k < 3; ++k) t.translation[std::size_t(k)] = pos[k];
  return t;
}

bool drawable(const mjModel& m, int geom, int palm_root) {
  if (m.geom_group[geom] != 0) return false;  // 1: the hand's capsules, 2: the exoskeleton
  if (m.body_rootid[m.geom_bodyid[geom]] == palm_root) return false;
  const int type = m.geom_type[geom];
  return type == mjGEOM_BOX || type == mjGEOM_SPHERE || type == mjGEOM_CYLINDER ||
         type == mjGEOM_CAPSULE || type == mjGEOM_ELLIPSOID;
}

SceneShape shape_of(const mjModel& m, const mjData& d, int g) {
  SceneShape s;
  const mjtNum* size = m.geom_size + 3 * g;
  switch (m.geom_type[g]) {
    case mjGEOM_BOX:
      s.kind = ShapeKind::Box;
      s.half_extent_m = {size[0], size[1], size[2]};
      break;
    case mjGEOM_SPHERE:
      s.kind = ShapeKind::Sphere;
      s.half_extent_m = {size[0], size[0], size[0]};
      break;
    case mjGEOM_ELLIPSOID:  // drawn as its bounding box: none of the task scenes has one
      s.kind = ShapeKind::Box;
      s.half_extent_m = {size[0], size[1], size[2]};
      break;
    default:  // cylinder; a capsule as the cylinder it encloses, caps included
      s.kind = ShapeKind::Cylinder;
      s.half_extent_m = {size[0], size[0],
                         size[1] + (m.geom_type[g] == mjGEOM_CAPSULE ? size[0] : 0.0)};
      break;
  }
  s.pose = pose_of(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g);
  const int mat = m.geom_matid[g];
  const float* rgba = mat >= 0 ? m.mat_rgba + 4 * mat : m.geom_rgba + 4 * g;
  for (int k = 0; k < 4; ++k) s.rgba[std::size_t(k)] = rgba[k];
  const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
  if (name == nullptr) name = mj_id2name(&m, mjOBJ_BODY, m.geom_bodyid[g]);
  if (name != nullptr) s.name = name;
  return s;
}

}  // namespace

TaskSceneShapes::TaskSceneShapes(const std::filesystem::path& scene)
    : scene_(scene), model_(load_mujoco_model(scene)) {
  data_.reset(mj_makeData(model_.get()));
  const mjModel& m = *model_;
  palm_body_ = mj_name2id(&m, mjOBJ_BODY, "palm");
  if (palm_body_ < 0) throw ConfigError(scene.string() + ": no body 'palm' to draw the objects by");
  const int palm_root = m.body_rootid[palm_body_];
  for (int g = 0; g < m.ngeom; ++g)
    if (drawable(m, g, palm_root)) geoms_.push_back(g);
}

TaskSceneShapes::~TaskSceneShapes() = default;

SceneProps TaskSceneShapes::shapes(const SceneSnapshot& snapshot) const {
  const mjModel& m = *model_;
  mjData& d = *data_;
  SceneProps out;
  if (snapshot.qpos.size() != std::size_t(m.nq) ||
      snapshot.mocap_pos.size() != 3 * std::size_t(m.nmocap) ||
      snapshot.mocap_quat.size() != 4 * std::size_t(m.nmocap))
    return out;
  std::copy(snapshot.qpos.begin(), snapshot.qpos.end(), d.qpos);
  std::copy(snapshot.mocap_pos.begin(), snapshot.mocap_pos.end(), d.mocap_pos);
  std::copy(snapshot.mocap_quat.begin(), snapshot.mocap_quat.end(), d.mocap_quat);
  mj_kinematics(&m, &d);
  // The view's frame: the world's axes (the table lies flat), its origin at the palm, where the
  // view draws the hands, turned as the palm is.
  const model::RigidTransform palm = pose_of(d.xpos + 3 * palm_body_, d.xmat + 9 * palm_body_);
  model::RigidTransform world_to_view;
  for (int k = 0; k < 3; ++k)
    world_to_view.translation[std::size_t(k)] = -palm.translation[std::size_t(k)];
  out.hands_pose.rotation = palm.rotation;
  out.shapes.reserve(geoms_.size());
  for (int g : geoms_) {
    SceneShape s = shape_of(m, d, g);
    s.pose = world_to_view * s.pose;
    out.shapes.push_back(std::move(s));
  }
  return out;
}

SceneProps StudioSceneProps::poll() {
  SimRig* sim = rig_.sim_rig();
  if (sim == nullptr || !sim->config().task_file) return {};
  const std::filesystem::path& scene = sim->scene_path();
  if (!shapes_ || shapes_->scene() != scene) {
    shapes_.reset();
    if (failed_scene_ == scene.string()) return {};
    try {
      shapes_ = std::make_unique<TaskSceneShapes>(scene);
    } catch (const Error& e) {
      failed_scene_ = scene.string();
      std::cerr << "seedumi-studio: 3D view: no task objects: " << e.what() << "\n";
      return {};
    }
  }
  // The recorded side: the robot's simulation when it is driven externally (teleoperation).
  const bool robot = sim->config().drive == RobotDrive::External;
  SceneProps props =
      shapes_->shapes(sim->snapshot(robot ? EncoderSide::Robot : EncoderSide::Human));
  props.caption =
      robot ? "objects: robot's sim (recorded side)" : "objects: operator's sim (recorded side)";
  return props;
}

}  // namespace seedumi::studio
