#pragma once
// Feeds the 3D hands panel from the hub: the robot pose is the measured joint
// state; the human pose is the human-worn exoskeleton's encoder reading.
#include <filesystem>
#include <functional>

#include "core/stream/stream_hub.hpp"
#include "widgets/exo/hand_pose_source.hpp"

namespace seedumi::studio {

class HubHandPoseSource final : public HandPoseSource {
 public:
  // Fills `out` and returns true when something else (the review's playhead) should be shown
  // instead of the live hands.
  using OverridePoses = std::function<bool(HandPoses& out)>;
  // The task scene's objects around the live hands (app/studio/task_scene_props.hpp).
  using PropsSource = std::function<SceneProps()>;

  explicit HubHandPoseSource(const StreamHub& hub) : hub_(hub) {}
  void setReviewPoses(OverridePoses review) { review_ = std::move(review); }
  void setProps(PropsSource props) { props_ = std::move(props); }
  HandPoses poses() const override;

 private:
  const StreamHub& hub_;
  OverridePoses review_;
  PropsSource props_;
};

// resources/hand, where the hand and exoskeleton URDFs live ($SEEDUMI_RESOURCES honoured).
std::filesystem::path hand_model_dir();

}  // namespace seedumi::studio
