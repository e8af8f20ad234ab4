#include "core/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace seedumi::model {

Vec3 RigidTransform::rotate(const Vec3& v) const {
  const auto& r = rotation;
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

Vec3 RigidTransform::apply(const Vec3& p) const {
  const Vec3 q = rotate(p);
  return {q[0] + translation[0], q[1] + translation[1], q[2] + translation[2]};
}

RigidTransform RigidTransform::operator*(const RigidTransform& rhs) const {
  RigidTransform out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += rotation[i * 3 + k] * rhs.rotation[k * 3 + j];
      out.rotation[i * 3 + j] = s;
    }
  }
  out.translation = apply(rhs.translation);
  return out;
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.rotation[i * 3 + j] = rotation[j * 3 + i];
  }
  const Vec3 t = out.rotate(translation);
  out.translation = {-t[0], -t[1], -t[2]};
  return out;
}

std::array<float, 16> RigidTransform::to_column_major_4x4() const {
  std::array<float, 16> m{};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      m[col * 4 + row] = static_cast<float>(rotation[row * 3 + col]);
  }
  for (int row = 0; row < 3; ++row) m[12 + row] = static_cast<float>(translation[row]);
  m[15] = 1.0f;
  return m;
}

void Aabb::add(const Vec3& p) {
  for (int i = 0; i < 3; ++i) {
    min[i] = std::min(min[i], p[i]);
    max[i] = std::max(max[i], p[i]);
  }
}

void Aabb::merge(const Aabb& other) {
  if (other.empty()) return;
  add(other.min);
  add(other.max);
}

Vec3 Aabb::centre() const {
  return {(min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2};
}

std::array<Vec3, 8> Aabb::corners() const {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[i] = {(i & 1) ? max[0] : min[0], (i & 2) ? max[1] : min[1], (i & 4) ? max[2] : min[2]};
  }
  return c;
}

std::optional<double> intersect(const Ray& ray, const Aabb& box) {
  if (box.empty()) return std::nullopt;
  double t_enter = 0.0;
  double t_exit = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double d = ray.direction[i];
    if (std::abs(d) < 1e-15) {
      // Parallel to this slab: inside it or never.
      if (ray.origin[i] < box.min[i] || ray.origin[i] > box.max[i]) return std::nullopt;
      continue;
    }
    double t0 = (box.min[i] - ray.origin[i]) / d;
    double t1 = (box.max[i] - ray.origin[i]) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return std::nullopt;
  }
  return t_enter;
}

Aabb TriangleMesh::bounds() const {
  Aabb b;
  for (std::size_t i = 0; i + 2 < positions.size(); i += 3) {
    b.add(Vec3{positions[i], positions[i + 1], positions[i + 2]});
  }
  return b;
}

void TriangleMesh::append(const TriangleMesh& other, const RigidTransform& transform) {
  const auto base = static_cast<std::uint32_t>(vertex_count());
  for (std::size_t i = 0; i + 2 < other.positions.size(); i += 3) {
    const Vec3 p =
        transform.apply({other.positions[i], other.positions[i + 1], other.positions[i + 2]});
    const Vec3 n = transform.rotate({other.normals[i], other.normals[i + 1], other.normals[i + 2]});
    for (int k = 0; k < 3; ++k) {
      positions.push_back(static_cast<float>(p[k]));
      normals.push_back(static_cast<float>(n[k]));
    }
  }
  for (std::uint32_t index : other.indices) indices.push_back(base + index);
}

namespace {

void push_vertex(TriangleMesh& m, const Vec3& p, const Vec3& n) {
  for (int k = 0; k < 3; ++k) {
    m.positions.push_back(static_cast<float>(p[k]));
    m.normals.push_back(static_cast<float>(n[k]));
  }
}

}  // namespace

TriangleMesh make_box(const Vec3& size) {
  TriangleMesh m;
  const Vec3 h{size[0] / 2, size[1] / 2, size[2] / 2};
  // One quad per face, own vertices so the normals stay flat.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      Vec3 n{0, 0, 0};
      n[axis] = sign;
      const auto base = static_cast<std::uint32_t>(m.vertex_count());
      const double su[4] = {-1, 1, 1, -1};
      const double sv[4] = {-1, -1, 1, 1};
      for (int c = 0; c < 4; ++c) {
        Vec3 p{0, 0, 0};
        p[axis] = sign * h[axis];
        p[u] = su[c] * h[u];
        p[v] = sv[c] * h[v];
        push_vertex(m, p, n);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
  return m;
}

TriangleMesh make_sphere(double radius, int slices, int stacks) {
  TriangleMesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * std::numbers::pi * j / slices;
      const Vec3 n{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                   std::cos(theta)};
      push_vertex(m, {radius * n[0], radius * n[1], radius * n[2]}, n);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(stacks); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(slices); ++j) {
      const std::uint32_t a = i * row + j;
      const std::uint32_t b = a + row;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  return m;
}

TriangleMesh make_cylinder(double radius, double length, int slices) {
  TriangleMesh m;
  const double hz = length / 2;
  // Side: a ring of vertices at each end with radial normals.
  for (int j = 0; j <= slices; ++j) {
    const double phi = 2 * std::numbers::pi * j / slices;
    const Vec3 n{std::cos(phi), std::sin(phi), 0};
    push_vertex(m, {radius * n[0], radius * n[1], -hz}, n);
    push_vertex(m, {radius * n[0], radius * n[1], hz}, n);
  }
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(slices); ++j) {
    const std::uint32_t a = 2 * j;
    m.indices.insert(m.indices.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
  // Caps: a centre vertex and a ring with axial normals.
  for (int sign = -1; sign <= 1; sign += 2) {
    const Vec3 n{0, 0, static_cast<double>(sign)};
    const auto centre = static_cast<std::uint32_t>(m.vertex_count());
    push_vertex(m, {0, 0, sign * hz}, n);
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * std::numbers::pi * j / slices;
      push_vertex(m, {radius * std::cos(phi), radius * std::sin(phi), sign * hz}, n);
    }
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(slices); ++j) {
      const std::uint32_t a = centre + 1 + j;
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {centre, a, a + 1});
      } else {
        m.indices.insert(m.indices.end(), {centre, a + 1, a});
      }
    }
  }
  return m;
}

}  // namespace seedumi::model
