#include "app/studio/exo_adapter.hpp"

#include "drivers/sim/mujoco_model.hpp"

namespace seedumi::studio {
namespace {

// The newest row of a stream, its first kJointCount channels; none before the first sample.
std::optional<JointVector> latest_joints(const StreamHub& hub, StreamKind kind) {
  const TimeNs last_ns = hub.last_host_ns(kind);
  if (last_ns < 0) return std::nullopt;
  const HistorySnapshot snap = hub.history(kind).snapshot_since(last_ns);
  if (snap.rows() == 0 || snap.width < kJointCount) return std::nullopt;
  JointVector out{};
  const std::size_t row = snap.rows() - 1;
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = snap.value(row, j);
  return out;
}

}  // namespace

HandPoses HubHandPoseSource::poses() const {
  HandPoses p;
  if (review_ && review_(p)) return p;
  // Joint state holds 20 positions (rad) then 20 efforts; the first 20 are the pose.
  p.robot_rad = latest_joints(hub_, StreamKind::RobotJointState);
  // The human hand has no joint sensor: its pose estimate is the human unit's
  // encoder reading, which the firmware zeroes at the design zero so it sits
  // near the joint angle (core/exo/exo_unit.hpp). It bends away from the true
  // angle along the linkage's nonlinearity, which is what the mapping learns;
  // for a live picture of the operator's hand that error is small.
  p.human_rad = latest_joints(hub_, StreamKind::HumanEncoders);
  if (props_) p.props = props_();
  return p;
}

std::filesystem::path hand_model_dir() {
  return default_resources_dir() / "hand";
}

}  // namespace seedumi::studio
