#include "widgets/exo/exo_scene.hpp"

#include <algorithm>
#include <cstdio>

namespace seedumi {

std::shared_ptr<const ExoModels> ExoModels::load(const std::filesystem::path& hand_dir) {
  auto models = std::make_shared<ExoModels>(
      ExoModels{model::HandModel::load_urdf(hand_dir / "seedumi_hand.urdf"),
                model::HandModel::load_urdf(hand_dir / "seedumi_exo.urdf")});
  return models;
}

ExoScene::ExoScene(std::shared_ptr<const ExoModels> models) : models_(std::move(models)) {
  setPoses({});
}

const model::HandModel& ExoScene::model(HandLayer layer) const {
  return layer == HandLayer::Hand ? models_->hand : models_->exo;
}

void ExoScene::setPoses(const HandPoses& poses) {
  poses_ = poses;
  const std::optional<JointVector>* sides[2] = {&poses_.human_rad, &poses_.robot_rad};
  for (int s = 0; s < 2; ++s) {
    const JointVector angles = sides[s]->value_or(JointVector{});
    for (int l = 0; l < 2; ++l) {
      std::vector<model::RigidTransform>& world = world_[s][l];
      model(static_cast<HandLayer>(l)).forward_kinematics(angles, world);
      for (model::RigidTransform& t : world) t = poses_.props.hands_pose * t;
    }
  }
}

bool ExoScene::visible(HandSide side) const {
  return side == HandSide::Human ? poses_.human_rad.has_value() : poses_.robot_rad.has_value();
}

const std::vector<model::RigidTransform>& ExoScene::linkWorld(HandSide side,
                                                              HandLayer layer) const {
  return world_[static_cast<int>(side)][static_cast<int>(layer)];
}

std::optional<ScenePick> ExoScene::pick(const model::Ray& world_ray) const {
  std::optional<ScenePick> best;
  for (HandSide side : {HandSide::Robot, HandSide::Human}) {
    if (!visible(side)) continue;
    for (HandLayer layer : {HandLayer::Hand, HandLayer::Exo}) {
      const model::HandModel& m = model(layer);
      const auto hit = model::pick_link(m, linkWorld(side, layer), world_ray);
      if (!hit || (best && best->distance <= hit->distance)) continue;
      best = makePick(side, layer, hit->link, hit->distance);
    }
  }
  return best;
}

ScenePick ExoScene::makePick(HandSide side, HandLayer layer, std::size_t link,
                             double distance) const {
  const model::HandModel& m = model(layer);
  ScenePick p;
  p.side = side;
  p.layer = layer;
  p.link = link;
  p.distance = distance;
  const model::ModelLink& l = m.links().at(link);
  p.link_name = l.name;
  if (l.parent_joint) {
    const model::ModelJoint& j = m.joints()[*l.parent_joint];
    p.joint_name = j.name;
    p.layout_index = j.layout_index;
  }
  return p;
}

std::string ExoScene::describe(const ScenePick& pick) const {
  const char* side = pick.side == HandSide::Human ? "human" : "robot";
  const char* layer = pick.layer == HandLayer::Hand ? "hand" : "exoskeleton";
  std::string out = pick.joint_name.empty() ? pick.link_name + " (base)" : pick.joint_name;
  if (pick.layout_index) {
    char buf[96];
    auto angle = [&](const std::optional<JointVector>& v) -> std::string {
      if (!v) return "-";
      std::snprintf(buf, sizeof buf, "%+.2f rad", (*v)[*pick.layout_index]);
      return buf;
    };
    out += "   human " + angle(poses_.human_rad) + "   robot " + angle(poses_.robot_rad);
  }
  out += std::string("   (") + side + " " + layer + ", link " + pick.link_name + ")";
  return out;
}

model::Aabb ExoScene::restBounds() const {
  model::Aabb box;
  const JointVector zero{};
  for (HandLayer layer : {HandLayer::Hand, HandLayer::Exo}) {
    const model::HandModel& m = model(layer);
    const auto world = m.forward_kinematics(zero);
    for (std::size_t i = 0; i < world.size(); ++i) {
      if (m.links()[i].bounds.empty()) continue;
      const model::RigidTransform t = poses_.props.hands_pose * world[i];
      for (const model::Vec3& c : m.links()[i].bounds.corners()) box.add(t.apply(c));
    }
  }
  return box;
}

model::Aabb ExoScene::frameBounds() const {
  model::Aabb box = restBounds();
  for (const SceneShape& shape : poses_.props.shapes) {
    const model::Vec3& h = shape.half_extent_m;
    if (std::max({h[0], h[1], h[2]}) > kFramedShapeHalfM) continue;
    for (const model::Vec3& c : shape_corners(shape)) box.add(c);
  }
  return box;
}

}  // namespace seedumi
