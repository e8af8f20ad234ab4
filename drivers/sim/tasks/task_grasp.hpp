#pragma once
// The operator's grasp for a task. The calibration postures
// (grasp_postures.cpp) were solved for objects fixed to the table; a free
// body needs a grasp that holds it on its own (fingertips below a ball's
// equator, a pad held between fingers and palm, a can supported so the
// thumb reaches its button). A task file may give its own contact posture
// and closure (task.grasp.contact_posture_rad / closure_rad, solved by
// inverse kinematics for the task's object, see docs/TASKS.md); without
// them the grasp type's calibration postures are used. The rules that turn
// them into pre-shape and closed targets are those of the calibration grasps.
#include <array>
#include <optional>

#include "core/hand/hand_layout.hpp"
#include "drivers/sim/grasp_intent.hpp"

namespace seedumi {

struct TaskSpec;

struct TaskGrasp {
  JointVector contact_rad{};  // fingertip pads on the object's surface
  JointVector closure_rad{};  // the joint change the operator means by one "squeeze"
  std::array<bool, kFingerCount> fingers_used{};
  // Set when the task file gives no posture: the calibration grasp's own
  // pre-shape and closure rules apply unchanged.
  std::optional<GraspType> calibration;
};

// ConfigError when the task file names an unknown grasp type.
TaskGrasp task_grasp(const TaskSpec& spec);

// The used fingers opened (the thumb backed off along its closure), ready to approach.
JointVector task_preshape(const TaskGrasp& grasp);
// Contact plus squeeze x closure, within the joint limits.
JointVector task_closed(const TaskGrasp& grasp, double squeeze);

}  // namespace seedumi
