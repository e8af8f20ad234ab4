#include "widgets/exo/scene_props.hpp"

namespace seedumi {

std::array<model::Vec3, 8> shape_corners(const SceneShape& shape) {
  const model::Vec3& h = shape.half_extent_m;
  const model::Vec3 half = shape.kind == ShapeKind::Box      ? h
                           : shape.kind == ShapeKind::Sphere ? model::Vec3{h[0], h[0], h[0]}
                                                             : model::Vec3{h[0], h[0], h[2]};
  model::Aabb box;
  box.add({-half[0], -half[1], -half[2]});
  box.add(half);
  std::array<model::Vec3, 8> out = box.corners();
  for (model::Vec3& c : out) c = shape.pose.apply(c);
  return out;
}

}  // namespace seedumi
