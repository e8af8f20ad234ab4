#pragma once
// The task scene's objects as the 3D hands view draws them: plain primitives
// (box, sphere, cylinder) with a size, a pose in the hand's frame and a
// colour. The studio fills them from the simulation's geoms (app/studio); the
// view knows nothing of MuJoCo or the rig.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/geometry.hpp"

namespace seedumi {

enum class ShapeKind : std::uint8_t { Box = 0, Sphere, Cylinder };

struct SceneShape {
  ShapeKind kind = ShapeKind::Box;
  // Box: half the edge along x, y, z. Sphere: the radius in x (y, z ignored).
  // Cylinder: the radius in x, half the length in z (its axis is z).
  model::Vec3 half_extent_m{0, 0, 0};
  model::RigidTransform pose;  // shape frame -> the view's frame (SceneProps)
  std::array<float, 4> rgba{0.5f, 0.5f, 0.5f, 1.0f};
  std::string name;  // the geom's name, or its body's; may be empty
};

struct SceneProps {
  // Shapes are in the view's frame: at the palm's origin but upright (the world's axes), so the
  // table lies flat under the hands whichever way the wrist turns.
  std::vector<SceneShape> shapes;
  // The palm's frame -> the view's frame (the palm's orientation in the world, no
  // translation): both hands are drawn turned by it. Identity without a task scene.
  model::RigidTransform hands_pose;
  // Whose simulation the objects are from, for the legend ("task objects: robot side").
  std::string caption;
  bool empty() const { return shapes.empty(); }
};

// The corners of a shape's bounding box in the hand's frame (the sketch view's
// wireframe, the camera's framing).
std::array<model::Vec3, 8> shape_corners(const SceneShape& shape);

}  // namespace seedumi
