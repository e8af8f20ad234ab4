#pragma once
// Feeds the 3D hands panel from the hub: the robot pose is the measured joint
// state; the human pose is the human-worn exoskeleton's encoder reading.
#include <filesystem>

#include "core/stream/stream_hub.hpp"
#include "widgets/exo/hand_pose_source.hpp"

namespace seedumi::studio {

class HubHandPoseSource final : public HandPoseSource {
 public:
  explicit HubHandPoseSource(const StreamHub& hub) : hub_(hub) {}
  HandPoses poses() const override;

 private:
  const StreamHub& hub_;
};

// resources/hand, where the hand and exoskeleton URDFs live ($SEEDUMI_RESOURCES honoured).
std::filesystem::path hand_model_dir();

}  // namespace seedumi::studio
