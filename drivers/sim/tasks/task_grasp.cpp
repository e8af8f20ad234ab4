#include "drivers/sim/tasks/task_grasp.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi {
namespace {

// As grasp_postures.cpp's pre-shape: the used fingers extend (mcp_flex,
// mcp_abd, pip, dip), the thumb backs off along its closure by this many closures.
constexpr std::array<double, kJointsPerFinger> kFingerOpenRad{0.55, 0.0, 0.60, 0.40};
constexpr double kThumbBackOff = 1.2;
constexpr double kUsedClosureRad = 0.05;  // a finger with a larger closure joins the grasp

}  // namespace

TaskGrasp task_grasp(const TaskSpec& spec) {
  const auto type = grasp_type_from_name(spec.grasp_type);
  if (!type)
    throw ConfigError(spec.file.string() + ": unknown grasp type '" + spec.grasp_type + "'");
  TaskGrasp g;
  if (!spec.contact_posture_rad) {
    g.contact_rad = contact_posture(*type);
    g.closure_rad = closed_posture(*type, 1.0);
    for (std::size_t j = 0; j < kJointCount; ++j) g.closure_rad[j] -= g.contact_rad[j];
    g.fingers_used = grasp_fingers(*type);
    g.calibration = type;
    return g;
  }
  g.contact_rad = *spec.contact_posture_rad;
  g.closure_rad = spec.closure_rad.value_or(JointVector{});
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto f = static_cast<std::size_t>(HandLayout::wuji().joint(j).finger);
    if (std::abs(g.closure_rad[j]) >= kUsedClosureRad) g.fingers_used[f] = true;
  }
  return g;
}

JointVector task_preshape(const TaskGrasp& grasp) {
  if (grasp.calibration) return preshape_posture(*grasp.calibration);
  JointVector q = grasp.contact_rad;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    if (!grasp.fingers_used[static_cast<std::size_t>(info.finger)]) continue;
    q[j] -= info.finger == Finger::Thumb ? kThumbBackOff * grasp.closure_rad[j]
                                         : kFingerOpenRad[info.joint_in_finger];
  }
  return HandLayout::wuji().clamp(q);
}

JointVector task_closed(const TaskGrasp& grasp, double squeeze) {
  if (grasp.calibration) return closed_posture(*grasp.calibration, squeeze);
  JointVector q = grasp.contact_rad;
  for (std::size_t j = 0; j < kJointCount; ++j)
    q[j] += std::max(squeeze, 0.0) * grasp.closure_rad[j];
  return HandLayout::wuji().clamp(q);
}

}  // namespace seedumi
