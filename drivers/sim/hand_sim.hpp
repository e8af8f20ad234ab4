#pragma once
// One hand (robot or human) in its own copy of the rig scene: an mjModel /
// mjData pair stepped at the scene's 1 kHz, the hand mount placed at the
// selected object's grasp pose, and the ground truth of every contact with
// that object. Human and robot each own a HandSim: they act on the same fixed
// object in separate simulations, as in calibration (human demo first, robot
// replay later).
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/sim_objects.hpp"
#include "drivers/sim/sim_params.hpp"
#include "drivers/sim/wrist.hpp"

namespace seedumi {

struct ContactState {
  std::array<bool, kFingerCount> finger_in_contact{};
  std::array<bool, kJointCount> joint_loaded{};  // some contact sits distal to the joint
  JointVector external_torque_nm{};              // from object contacts; + closes the joint
  bool palm_in_contact = false;
  double normal_force_n = 0.0;  // sum over contacts with the object
  int contact_count = 0;
  bool any() const { return contact_count > 0; }
};

// The hand mount (the wrist flange) in the world: the same pose type the wrist uses.
using MountPose = WristPose;

class HandSim {
 public:
  HandSim(const std::filesystem::path& scene_path, const HandDynamics& dynamics);

  // Selects the object the hand works on: the mount goes to its grasp pose
  // and only that object's contacts are enabled (FreeSpace: none). Resets.
  void set_object(SimObject object);
  // The same, keeping the hand's current posture and mount pose (the live
  // rig moving on to the next object without a jump).
  void switch_object(SimObject object);
  SimObject object() const { return object_; }
  // Task scenes: contacts of the hand with any geom of these bodies are the
  // object contacts (empty: the selected calibration object's, as before).
  void set_contact_bodies(std::vector<int> body_ids);
  // Limp: the servos stop pulling (a disabled hand); only damping and friction remain.
  enum class ServoMode : std::uint8_t { Active = 0, Limp };
  void set_servo_mode(ServoMode mode);
  // The grasp pose of an object (the palm frame), from the scene's grasp site.
  MountPose grasp_pose(SimObject object) const;
  // The palm's pose relative to the object's grasp pose for the grasps that
  // follow (a Randomised approach); set_object() clears it. Moves the mount
  // now and is kept across resets. The robot replaying a human demo sets the
  // demo's approach, so both hands meet the object the same way.
  void set_approach(const GraspApproach& approach);
  const GraspApproach& approach() const { return approach_; }
  // The mount pose for an object's grasp with an approach applied.
  MountPose approach_pose(SimObject object, const GraspApproach& approach) const;
  // Moves the hand mount (the wrist); physics takes it from the next step.
  void set_mount_pose(const MountPose& pose);
  // A floating hand (task scenes) is put at the mount pose, at rest; the weld
  // then keeps it there. Call after a jump of the mount (a reset, a new start);
  // nothing to do for a hand that rides the mount directly.
  void place_hand_at_mount();

  // Joint positions (clamped to limits), zero velocity, time zero.
  void reset(const JointVector& q0_rad);
  // One physics step toward the servo set-points. Non-finite set-points hold
  // the previous ones. A MuJoCo failure (instability) resets to the last
  // reset posture and raises the instability counter instead of throwing.
  void step(const JointVector& setpoint_rad);

  // Kinematics only (no physics step, state restored after): per finger, the
  // smallest distance from its distal phalanx (the pad) or from any of its
  // phalanges to the selected object with the hand at q, up to search_m
  // (farther, or no object: search_m). Negative: penetration. The grasp
  // solver closes fingers on the object with it.
  enum class Phalanges : std::uint8_t { Distal = 0, All };
  std::array<double, kFingerCount> finger_clearance_m(const JointVector& q_rad, double search_m,
                                                      Phalanges phalanges = Phalanges::Distal);

  double time_s() const;
  double timestep_s() const;
  JointVector positions() const;
  JointVector velocities() const;
  JointVector efforts() const;
  std::array<bool, kJointCount> effort_limited() const;
  const ContactState& contacts() const { return contacts_; }
  int instability_count() const { return instabilities_; }
  const HandDynamics& dynamics() const { return dynamics_; }

  const mjModel& model() const { return *scene_.model; }
  const mjData& data() const { return *scene_.data; }
  // Task scenes place their free bodies and props here between steps.
  mjData& mutable_data() { return *scene_.data; }
  const SceneIndex& index() const { return scene_.index; }
  const std::filesystem::path& scene_path() const { return scene_.path; }

 private:
  void update_contacts();
  void apply_object_affinity();
  bool is_hand_body(int body) const;

  LoadedScene scene_;
  HandDynamics dynamics_;
  SimObject object_ = SimObject::FreeSpace;
  std::vector<MountPose> grasp_poses_;  // per index().objects entry
  MountPose free_pose_;
  GraspApproach approach_;
  JointVector last_setpoint_{};
  JointVector reset_posture_{};
  ContactState contacts_;
  std::vector<double> masked_efc_;
  std::vector<double> qfrc_contact_;
  std::vector<int> contact_bodies_;
  int instabilities_ = 0;
};

}  // namespace seedumi
