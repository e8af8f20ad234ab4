#pragma once
// What both 3D views draw: the hand model and the exoskeleton layer, posed
// twice (human side, robot side) from a HandPoses, and which joint a ray
// through the scene points at. No GL and no widgets here, so the OpenGL view
// and its software fallback show and name exactly the same thing.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/hand_model.hpp"
#include "widgets/exo/hand_pose_source.hpp"

namespace seedumi {

enum class HandSide : std::uint8_t { Human = 0, Robot = 1 };
enum class HandLayer : std::uint8_t { Hand = 0, Exo = 1 };  // Exo: the exoskeleton's outer links

struct ExoModels {
  model::HandModel hand;
  model::HandModel exo;
  // seedumi_hand.urdf and seedumi_exo.urdf from `hand_dir` (resources/hand);
  // throws what HandModel::load_urdf throws.
  static std::shared_ptr<const ExoModels> load(const std::filesystem::path& hand_dir);
};

struct ScenePick {
  HandSide side = HandSide::Robot;
  HandLayer layer = HandLayer::Hand;
  std::size_t link = 0;
  std::string link_name;
  std::string joint_name;                   // the joint that moves the link; empty for the palm
  std::optional<std::size_t> layout_index;  // that joint's place in the joint vector
  double distance = 0.0;
};

class ExoScene {
 public:
  explicit ExoScene(std::shared_ptr<const ExoModels> models);

  const ExoModels& models() const { return *models_; }
  const model::HandModel& model(HandLayer layer) const;
  // Recomputes the link transforms (turned by poses.props.hands_pose); a side without angles
  // is hidden.
  void setPoses(const HandPoses& poses);
  const HandPoses& poses() const { return poses_; }
  const SceneProps& props() const { return poses_.props; }
  bool visible(HandSide side) const;
  const std::vector<model::RigidTransform>& linkWorld(HandSide side, HandLayer layer) const;

  // The nearest link of any visible hand and layer the ray meets (its box: the
  // software view's picking; the OpenGL view reads an ID buffer instead).
  std::optional<ScenePick> pick(const model::Ray& world_ray) const;
  // The pick for a known link (names and joint filled in), e.g. from an ID buffer.
  ScenePick makePick(HandSide side, HandLayer layer, std::size_t link, double distance) const;
  // One line for the overlay: the joint and both sides' angles.
  std::string describe(const ScenePick& pick) const;
  // Both hands at the zero pose (turned as the task scene has them), to frame the camera.
  model::Aabb restBounds() const;
  // What the camera frames: the hands at rest and the task objects within reach (the table
  // and other shapes larger than kFramedShapeHalfM are left out, or the hands would be specks).
  static constexpr double kFramedShapeHalfM = 0.2;
  model::Aabb frameBounds() const;

 private:
  std::shared_ptr<const ExoModels> models_;
  HandPoses poses_;
  // [side][layer]
  std::vector<model::RigidTransform> world_[2][2];
};

}  // namespace seedumi
