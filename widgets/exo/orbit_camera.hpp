#pragma once
// An orbit camera around a target point, z up: left drag orbits, the wheel
// zooms, right or middle drag pans. Both 3D views use it, so they frame the
// hands the same way and a pixel maps to the same ray.
#include <QMatrix4x4>
#include <QPointF>
#include <QSize>
#include <QVector3D>

#include "core/model/geometry.hpp"

namespace seedumi {

class OrbitCamera {
 public:
  static constexpr float kFieldOfViewDeg = 35.0f;

  // Looks at the box's centre from far enough to see all of it.
  void frame(const model::Aabb& box);

  void orbit(QPointF drag_px);    // yaw with x, pitch with y
  void zoom(double wheel_steps);  // > 0 closer
  void pan(QPointF drag_px, QSize viewport_px);

  QVector3D eye() const;
  QVector3D target() const { return target_; }
  float yawRad() const { return yaw_rad_; }
  float pitchRad() const { return pitch_rad_; }
  float distanceM() const { return distance_m_; }

  QMatrix4x4 view() const;
  QMatrix4x4 projection(QSize viewport_px) const;
  // Widget pixel (origin top left) -> world ray from the eye through it.
  model::Ray ray(QPointF pixel, QSize viewport_px) const;
  // World point -> widget pixel; nullopt behind the camera.
  std::optional<QPointF> project(const QVector3D& world, QSize viewport_px) const;

 private:
  QVector3D target_{0.04f, 0.0f, 0.0f};
  float yaw_rad_ = -1.1f;
  float pitch_rad_ = 0.55f;
  float distance_m_ = 0.4f;
};

}  // namespace seedumi
