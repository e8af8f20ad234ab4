#pragma once
// Poses of the live SimRig for the simulated camera (PoseSnapshotSource).
#include <mutex>
#include <vector>

#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/sim_rig.hpp"
#include "drivers/sim_camera/pose_snapshot.hpp"

namespace seedumi {

// The rig publishes its newest robot-side scene state; the camera asks for the
// state at each frame's sim time. This keeps a short history of what it saw,
// polled whenever the camera asks (every frame, 30 Hz), so the physics thread
// does no extra work for the camera.
class SimRigPoses final : public PoseSnapshotSource {
 public:
  SimRigPoses(const SimRig& rig, const mjModel& model)
      : rig_(rig), model_(model), index_(index_scene(model, rig.scene_path())), ring_(model) {}

  TimeNs latest_sim_time_ns() const override {
    poll();
    return ring_.latest_sim_time_ns();
  }
  bool snapshot_at(TimeNs sim_time_ns, PoseSnapshot& out) const override {
    poll();
    return ring_.snapshot_at(sim_time_ns, out);
  }

 private:
  void poll() const {
    std::lock_guard lock(mutex_);
    const SceneSnapshot s = rig_.snapshot(EncoderSide::Robot);
    if (s.device_ns == last_ns_) return;
    last_ns_ = s.device_ns;
    if (s.qpos.size() == static_cast<std::size_t>(model_.nq) &&
        s.mocap_pos.size() == 3 * static_cast<std::size_t>(model_.nmocap)) {
      // A task scene: the whole state, so the task's objects show where they are.
      ring_.publish(s.device_ns, s.qpos, s.mocap_pos, s.mocap_quat);
      return;
    }
    qpos_.assign(model_.qpos0, model_.qpos0 + model_.nq);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      qpos_[static_cast<std::size_t>(index_.qpos_adr[j])] = s.position_rad[j];
    }
    const auto nmocap = static_cast<std::size_t>(model_.nmocap);
    mocap_pos_.assign(3 * nmocap, 0.0);
    mocap_quat_.assign(4 * nmocap, 0.0);
    for (std::size_t i = 0; i < nmocap; ++i) mocap_quat_[4 * i] = 1.0;
    if (index_.mocap >= 0) {
      const auto id = static_cast<std::size_t>(index_.mocap);
      for (std::size_t k = 0; k < 3; ++k) mocap_pos_[3 * id + k] = s.mount.position_m[k];
      for (std::size_t k = 0; k < 4; ++k) mocap_quat_[4 * id + k] = s.mount.orientation_wxyz[k];
    }
    ring_.publish(s.device_ns, qpos_, mocap_pos_, mocap_quat_);
  }

  const SimRig& rig_;
  const mjModel& model_;
  SceneIndex index_;
  mutable std::mutex mutex_;  // the camera thread and status readers may both poll
  mutable PoseSnapshotRing ring_;
  mutable TimeNs last_ns_ = kNoDeviceTime;
  mutable std::vector<double> qpos_, mocap_pos_, mocap_quat_;
};

}  // namespace seedumi
