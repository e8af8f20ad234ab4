#include "widgets/exo/orbit_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <QVector4D>

namespace seedumi {
namespace {

constexpr float kRadPerPixel = 0.01f;
constexpr float kMaxPitchRad = 1.55f;  // just short of straight down, where "up" flips
constexpr float kMinDistanceM = 0.05f;
constexpr float kMaxDistanceM = 3.0f;

}  // namespace

void OrbitCamera::frame(const model::Aabb& box) {
  if (box.empty()) return;
  const model::Vec3 c = box.centre();
  target_ = QVector3D(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
  const double radius =
      std::hypot(box.max[0] - box.min[0], box.max[1] - box.min[1], box.max[2] - box.min[2]) / 2;
  const double half_fov = kFieldOfViewDeg * std::numbers::pi / 360.0;
  distance_m_ = std::clamp(static_cast<float>(radius / std::sin(half_fov) * 0.85), kMinDistanceM,
                           kMaxDistanceM);
}

void OrbitCamera::orbit(QPointF drag_px) {
  yaw_rad_ -= static_cast<float>(drag_px.x()) * kRadPerPixel;
  pitch_rad_ = std::clamp(pitch_rad_ + static_cast<float>(drag_px.y()) * kRadPerPixel,
                          -kMaxPitchRad, kMaxPitchRad);
}

void OrbitCamera::zoom(double wheel_steps) {
  distance_m_ = std::clamp(distance_m_ * static_cast<float>(std::pow(0.85, wheel_steps)),
                           kMinDistanceM, kMaxDistanceM);
}

void OrbitCamera::pan(QPointF drag_px, QSize viewport_px) {
  // One pixel moves the target by one pixel's worth of the view at the target's depth.
  const float metres_per_px = 2.0f * distance_m_ *
                              std::tan(kFieldOfViewDeg * std::numbers::pi_v<float> / 360.0f) /
                              static_cast<float>(std::max(1, viewport_px.height()));
  const QVector3D forward = (target_ - eye()).normalized();
  const QVector3D right = QVector3D::crossProduct(forward, QVector3D(0, 0, 1)).normalized();
  const QVector3D up = QVector3D::crossProduct(right, forward);
  target_ += (-right * static_cast<float>(drag_px.x()) + up * static_cast<float>(drag_px.y())) *
             metres_per_px;
}

QVector3D OrbitCamera::eye() const {
  const float cp = std::cos(pitch_rad_);
  return target_ + distance_m_ * QVector3D(cp * std::cos(yaw_rad_), cp * std::sin(yaw_rad_),
                                           std::sin(pitch_rad_));
}

QMatrix4x4 OrbitCamera::view() const {
  QMatrix4x4 v;
  v.lookAt(eye(), target_, QVector3D(0, 0, 1));
  return v;
}

QMatrix4x4 OrbitCamera::projection(QSize viewport_px) const {
  QMatrix4x4 p;
  const float aspect = static_cast<float>(std::max(1, viewport_px.width())) /
                       static_cast<float>(std::max(1, viewport_px.height()));
  p.perspective(kFieldOfViewDeg, aspect, distance_m_ * 0.05f, distance_m_ * 20.0f);
  return p;
}

model::Ray OrbitCamera::ray(QPointF pixel, QSize viewport_px) const {
  const QMatrix4x4 inv = (projection(viewport_px) * view()).inverted();
  const float x = static_cast<float>(2.0 * pixel.x() / std::max(1, viewport_px.width()) - 1.0);
  const float y = static_cast<float>(1.0 - 2.0 * pixel.y() / std::max(1, viewport_px.height()));
  auto unproject = [&](float z) {
    const QVector4D p = inv * QVector4D(x, y, z, 1.0f);
    return p.toVector3D() / p.w();
  };
  const QVector3D near_point = unproject(-1.0f);
  const QVector3D far_point = unproject(1.0f);
  const QVector3D d = far_point - near_point;
  return model::Ray{{near_point.x(), near_point.y(), near_point.z()}, {d.x(), d.y(), d.z()}};
}

std::optional<QPointF> OrbitCamera::project(const QVector3D& world, QSize viewport_px) const {
  const QVector4D clip = projection(viewport_px) * view() * QVector4D(world, 1.0f);
  if (clip.w() <= 1e-6f) return std::nullopt;
  const QVector3D ndc = clip.toVector3D() / clip.w();
  return QPointF((ndc.x() + 1.0) / 2.0 * viewport_px.width(),
                 (1.0 - ndc.y()) / 2.0 * viewport_px.height());
}

}  // namespace seedumi
