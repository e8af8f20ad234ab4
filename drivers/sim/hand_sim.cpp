#include "drivers/sim/hand_sim.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr int kObjectAffinity = 2;  // hand geoms have contype 2 (scene.xml)

}  // namespace

HandSim::HandSim(const std::filesystem::path& scene_path, const HandDynamics& dynamics)
    : scene_(load_scene(scene_path)), dynamics_(dynamics) {
  mjModel& m = *scene_.model;
  mjData& d = *scene_.data;
  apply_dynamics(m, scene_.index, dynamics_);
  if (std::abs(m.opt.timestep - 0.001) > 1e-9) {
    throw ConfigError(scene_path.string() +
                      ": the rig runs its physics at 1 kHz (timestep 0.001), the scene says " +
                      std::to_string(m.opt.timestep));
  }
  mj_forward(&m, &d);
  const auto site_pose = [&](int site) {
    MountPose pose;
    for (int k = 0; k < 3; ++k)
      pose.position_m[static_cast<std::size_t>(k)] = d.site_xpos[3 * site + k];
    mjtNum quat[4];
    mju_mat2Quat(quat, d.site_xmat + 9 * site);
    for (int k = 0; k < 4; ++k) pose.orientation_wxyz[static_cast<std::size_t>(k)] = quat[k];
    return pose;
  };
  for (const auto& entry : scene_.index.objects)
    grasp_poses_.push_back(site_pose(entry.grasp_site));
  free_pose_ = site_pose(scene_.index.free_site);
  masked_efc_.assign(static_cast<std::size_t>(m.njmax), 0.0);
  qfrc_contact_.assign(static_cast<std::size_t>(m.nv), 0.0);
  reset_posture_ = HandLayout::wuji().clamp(JointVector{});
  set_object(SimObject::FreeSpace);
}

MountPose HandSim::grasp_pose(SimObject object) const {
  const auto& objects = scene_.index.objects;
  if (object == SimObject::FreeSpace || objects.empty()) return free_pose_;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].object == object) return grasp_poses_[i];
  }
  (void)scene_.index.grasp_site(object);  // throws, naming the object and the scene's objects
  return free_pose_;
}

void HandSim::apply_object_affinity() {
  mjModel& m = *scene_.model;
  for (const auto& entry : scene_.index.objects)
    m.geom_conaffinity[entry.geom] = entry.object == object_ ? kObjectAffinity : 0;
}

MountPose HandSim::approach_pose(SimObject object, const GraspApproach& approach) const {
  const MountPose grasp = grasp_pose(object);
  mjtNum quat[4], offset[3], rotvec[3];
  for (int k = 0; k < 4; ++k) quat[k] = grasp.orientation_wxyz[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) rotvec[k] = approach.rotation_rad[static_cast<std::size_t>(k)];
  mju_rotVecQuat(offset, approach.offset_m.data(), quat);
  MountPose pose;
  for (int k = 0; k < 3; ++k)
    pose.position_m[static_cast<std::size_t>(k)] =
        grasp.position_m[static_cast<std::size_t>(k)] + offset[k];
  mjtNum turn[4] = {1.0, 0.0, 0.0, 0.0};
  const mjtNum angle = mju_norm3(rotvec);
  if (angle > 0.0) {
    mju_scl3(rotvec, rotvec, 1.0 / angle);
    mju_axisAngle2Quat(turn, rotvec, angle);
  }
  mjtNum out[4];
  mju_mulQuat(out, quat, turn);  // the turn is in the grasp frame
  for (int k = 0; k < 4; ++k) pose.orientation_wxyz[static_cast<std::size_t>(k)] = out[k];
  return pose;
}

void HandSim::set_approach(const GraspApproach& approach) {
  approach_ = approach;
  set_mount_pose(approach_pose(object_, approach_));
  place_hand_at_mount();
  mj_forward(scene_.model.get(), scene_.data.get());
}

void HandSim::set_object(SimObject object) {
  if (!(object == SimObject::FreeSpace) && !scene_.index.task_scene())
    (void)scene_.index.grasp_site(object);  // an object this scene lacks: a ConfigError
  object_ = object;
  approach_ = GraspApproach{};
  apply_object_affinity();
  reset(reset_posture_);
}

void HandSim::switch_object(SimObject object) {
  const mjData& d = *scene_.data;
  const int id = scene_.index.mocap;
  const MountPose mount{{d.mocap_pos[3 * id], d.mocap_pos[3 * id + 1], d.mocap_pos[3 * id + 2]},
                        {d.mocap_quat[4 * id], d.mocap_quat[4 * id + 1], d.mocap_quat[4 * id + 2],
                         d.mocap_quat[4 * id + 3]}};
  const double t = d.time;
  object_ = object;
  apply_object_affinity();
  reset(positions());
  set_mount_pose(mount);
  scene_.data->time = t;
  mj_forward(scene_.model.get(), scene_.data.get());
}

void HandSim::set_servo_mode(ServoMode mode) {
  HandDynamics d = dynamics_;
  if (mode == ServoMode::Limp) {
    for (auto& j : d.joints) j.kp_nm_per_rad = 0.0;
  }
  apply_dynamics(*scene_.model, scene_.index, d);
}

void HandSim::set_mount_pose(const MountPose& pose) {
  mjData& d = *scene_.data;
  const int id = scene_.index.mocap;
  for (int k = 0; k < 3; ++k)
    d.mocap_pos[3 * id + k] = pose.position_m[static_cast<std::size_t>(k)];
  for (int k = 0; k < 4; ++k)
    d.mocap_quat[4 * id + k] = pose.orientation_wxyz[static_cast<std::size_t>(k)];
}

void HandSim::place_hand_at_mount() {
  if (scene_.index.hand_float_qpos < 0) return;
  mjData& d = *scene_.data;
  const int id = scene_.index.mocap;
  double* q = d.qpos + scene_.index.hand_float_qpos;
  for (int k = 0; k < 3; ++k) q[k] = d.mocap_pos[3 * id + k];
  for (int k = 0; k < 4; ++k) q[3 + k] = d.mocap_quat[4 * id + k];
  for (int k = 0; k < 6; ++k) d.qvel[scene_.index.hand_float_dof + k] = 0.0;
}

void HandSim::reset(const JointVector& q0_rad) {
  const mjModel& m = *scene_.model;
  mjData& d = *scene_.data;
  reset_posture_ = HandLayout::wuji().clamp(q0_rad);
  mj_resetData(&m, &d);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    d.qpos[scene_.index.qpos_adr[j]] = reset_posture_[j];
    d.ctrl[scene_.index.actuator[j]] = reset_posture_[j];
  }
  last_setpoint_ = reset_posture_;
  set_mount_pose(approach_pose(object_, approach_));
  place_hand_at_mount();
  mj_forward(&m, &d);
  contacts_ = ContactState{};
}

void HandSim::step(const JointVector& setpoint_rad) {
  const mjModel& m = *scene_.model;
  mjData& d = *scene_.data;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (std::isfinite(setpoint_rad[j])) last_setpoint_[j] = setpoint_rad[j];
    d.ctrl[scene_.index.actuator[j]] = last_setpoint_[j];
  }
  const int bad_before = d.warning[mjWARN_BADQACC].number;
  bool failed = false;
  try {
    mj_step(&m, &d);
  } catch (const Error&) {
    failed = true;
  }
  // MuJoCo resets the data itself on a non-finite acceleration; either way
  // the hand restarts from its last reset posture at the current time.
  if (failed || d.warning[mjWARN_BADQACC].number != bad_before) {
    ++instabilities_;
    const double t = d.time;
    const MountPose mount{
        {d.mocap_pos[3 * scene_.index.mocap], d.mocap_pos[3 * scene_.index.mocap + 1],
         d.mocap_pos[3 * scene_.index.mocap + 2]},
        {d.mocap_quat[4 * scene_.index.mocap], d.mocap_quat[4 * scene_.index.mocap + 1],
         d.mocap_quat[4 * scene_.index.mocap + 2], d.mocap_quat[4 * scene_.index.mocap + 3]}};
    reset(reset_posture_);
    set_mount_pose(mount);
    place_hand_at_mount();
    d.time = t;
    return;
  }
  update_contacts();
}

void HandSim::update_contacts() {
  const mjModel& m = *scene_.model;
  mjData& d = *scene_.data;
  contacts_ = ContactState{};
  const bool task_objects = !contact_bodies_.empty();
  if ((scene_.index.object_geom(object_) < 0 && !task_objects) || d.ncon == 0) return;
  const int object_geom = task_objects ? -1 : scene_.index.object_geom(object_);
  const auto is_object = [&](int geom) {
    if (!task_objects) return geom == object_geom;
    const int body = m.geom_bodyid[geom];
    return std::find(contact_bodies_.begin(), contact_bodies_.end(), body) != contact_bodies_.end();
  };
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    int hand_geom = -1;
    if (is_object(c.geom1)) hand_geom = c.geom2;
    if (is_object(c.geom2)) hand_geom = c.geom1;
    if (hand_geom < 0) continue;
    // Task objects also touch the table and each other: only the hand counts.
    if (task_objects && !is_hand_body(m.geom_bodyid[hand_geom])) continue;
    ++contacts_.contact_count;
    mjtNum force[6];
    mj_contactForce(&m, &d, i, force);
    contacts_.normal_force_n += std::abs(force[0]);
    const auto body = static_cast<std::size_t>(m.geom_bodyid[hand_geom]);
    const int finger = scene_.index.body_finger[body];
    if (finger < 0) {
      contacts_.palm_in_contact = true;
      continue;
    }
    contacts_.finger_in_contact[static_cast<std::size_t>(finger)] = true;
    for (int b = static_cast<int>(body); b > 0; b = m.body_parentid[b]) {
      const int j = scene_.index.body_joint[static_cast<std::size_t>(b)];
      if (j < 0) break;
      contacts_.joint_loaded[static_cast<std::size_t>(j)] = true;
    }
  }
  if (contacts_.contact_count == 0) return;
  // External joint torques of the object contacts alone: J^T f over the
  // contact rows (joint limits and friction loss rows masked out).
  for (int r = 0; r < d.nefc; ++r) {
    const bool contact_row = d.efc_type[r] == mjCNSTR_CONTACT_PYRAMIDAL ||
                             d.efc_type[r] == mjCNSTR_CONTACT_ELLIPTIC ||
                             d.efc_type[r] == mjCNSTR_CONTACT_FRICTIONLESS;
    masked_efc_[static_cast<std::size_t>(r)] = contact_row ? d.efc_force[r] : 0.0;
  }
  mj_mulJacTVec(&m, &d, qfrc_contact_.data(), masked_efc_.data());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    contacts_.external_torque_nm[j] =
        qfrc_contact_[static_cast<std::size_t>(scene_.index.dof_adr[j])];
  }
}

void HandSim::set_contact_bodies(std::vector<int> body_ids) {
  contact_bodies_ = std::move(body_ids);
}

bool HandSim::is_hand_body(int body) const {
  // The palm and every phalanx (MuJoCo orders parents first), whether the
  // palm rides the mount or floats (welded to it).
  const mjModel& m = *scene_.model;
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    if (b == scene_.index.palm_body || m.body_mocapid[b] == scene_.index.mocap) return true;
  }
  return false;
}

double HandSim::time_s() const {
  return scene_.data->time;
}
double HandSim::timestep_s() const {
  return scene_.model->opt.timestep;
}

JointVector HandSim::positions() const {
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] = scene_.data->qpos[scene_.index.qpos_adr[j]];
  return q;
}

JointVector HandSim::velocities() const {
  JointVector v{};
  for (std::size_t j = 0; j < kJointCount; ++j) v[j] = scene_.data->qvel[scene_.index.dof_adr[j]];
  return v;
}

JointVector HandSim::efforts() const {
  JointVector f{};
  for (std::size_t j = 0; j < kJointCount; ++j)
    f[j] = scene_.data->actuator_force[scene_.index.actuator[j]];
  return f;
}

std::array<bool, kJointCount> HandSim::effort_limited() const {
  std::array<bool, kJointCount> out{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double limit = dynamics_.joints[j].effort_limit_nm;
    out[j] = std::abs(scene_.data->actuator_force[scene_.index.actuator[j]]) >= limit * 0.999;
  }
  return out;
}

}  // namespace seedumi
