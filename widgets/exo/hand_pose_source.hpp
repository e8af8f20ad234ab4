#pragma once
// What the 3D hands view needs from the world: "give me both hands' joint
// angles now", and on a task scene the objects around them. The live hub, a
// replayed episode and tests implement it.
#include <optional>

#include "core/hand/hand_layout.hpp"
#include "widgets/exo/scene_props.hpp"

namespace seedumi {

struct HandPoses {
  // Joint angles (rad) in HandLayout (vendor) order; empty while a side has
  // sent nothing, and that hand is then not drawn.
  std::optional<JointVector> human_rad;
  std::optional<JointVector> robot_rad;
  // The task scene's objects in the hands' frame; empty off a task scene (and in review).
  SceneProps props;
};

class HandPoseSource {
 public:
  virtual ~HandPoseSource() = default;
  virtual HandPoses poses() const = 0;
};

}  // namespace seedumi
