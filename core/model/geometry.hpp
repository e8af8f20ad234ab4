#pragma once
// Plain geometry types the hand model hands to its viewers: rigid transforms,
// boxes, rays and triangle meshes. No Eigen in the interface (Eigen stays in
// the .cpp files), no Qt: views convert at their edge.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace seedumi::model {

using Vec3 = std::array<double, 3>;

// x_world = rotation * x_local + translation; rotation row-major.
struct RigidTransform {
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 translation{0, 0, 0};

  Vec3 apply(const Vec3& p) const;
  Vec3 rotate(const Vec3& v) const;
  RigidTransform operator*(const RigidTransform& rhs) const;
  RigidTransform inverse() const;
  // Column-major 4x4 (OpenGL's layout), single precision.
  std::array<float, 16> to_column_major_4x4() const;
};

// Axis-aligned box in some frame. Empty (min > max) until a point is added.
struct Aabb {
  Vec3 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};

  bool empty() const { return min[0] > max[0]; }
  void add(const Vec3& p);
  void merge(const Aabb& other);
  Vec3 centre() const;
  std::array<Vec3, 8> corners() const;
};

struct Ray {
  Vec3 origin{0, 0, 0};
  Vec3 direction{0, 0, -1};  // need not be unit length
};

// Ray parameter t >= 0 where the ray enters the box, if it hits it (slab test).
std::optional<double> intersect(const Ray& ray, const Aabb& box);

// Indexed triangles: positions and normals are xyz triples, one per vertex.
struct TriangleMesh {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<std::uint32_t> indices;

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
  bool empty() const { return indices.empty(); }
  Aabb bounds() const;
  // Appends `other` with its vertices moved by `transform` (normals rotated).
  void append(const TriangleMesh& other, const RigidTransform& transform = {});
};

// Unit-free primitives as URDF describes them (metres), centred on the origin;
// the cylinder's axis is z, as in URDF.
TriangleMesh make_box(const Vec3& size);
TriangleMesh make_sphere(double radius, int slices = 12, int stacks = 8);
TriangleMesh make_cylinder(double radius, double length, int slices = 16);

}  // namespace seedumi::model
