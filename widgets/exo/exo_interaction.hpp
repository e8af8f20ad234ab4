#pragma once
// Mouse handling and the overlay shared by the OpenGL view and its software
// fallback: orbit (left drag), zoom (wheel), pan (right or middle drag), reset
// the camera (Home, double-click), and the joint under the mouse, re-picked
// when the camera or the poses change.
#include <functional>
#include <optional>

#include <QPoint>
#include <QString>

#include "widgets/exo/exo_scene.hpp"
#include "widgets/exo/orbit_camera.hpp"

class QKeyEvent;
class QMouseEvent;
class QPainter;
class QWheelEvent;

namespace seedumi {

class ExoInteraction {
 public:
  // What is under a pixel of a viewport of the given size.
  using Picker = std::function<std::optional<ScenePick>(QPointF pixel, QSize viewport_px)>;

  explicit ExoInteraction(const ExoScene& scene);
  ExoInteraction(const ExoInteraction&) = delete;  // the default picker points at this
  ExoInteraction& operator=(const ExoInteraction&) = delete;

  // Default: the scene's link boxes, ray-cast (what the software view shows).
  void setPicker(Picker picker) { picker_ = std::move(picker); }

  OrbitCamera& camera() { return camera_; }
  const OrbitCamera& camera() const { return camera_; }

  // Each returns true when the view has to repaint.
  bool mousePress(const QMouseEvent& event);
  bool mouseMove(const QMouseEvent& event, QSize viewport_px);
  bool mouseRelease(const QMouseEvent& event);
  bool wheel(const QWheelEvent& event);
  bool mouseDoubleClick(const QMouseEvent& event, QSize viewport_px);  // left: reset camera
  bool keyPress(const QKeyEvent& event, QSize viewport_px);            // Home: reset camera
  bool leave();
  // The start-up view again: default angles, framing both hands at rest.
  void resetCamera(QSize viewport_px);
  // After new poses: the same pixel may now show another joint.
  void repick(QSize viewport_px);

  const std::optional<ScenePick>& hovered() const { return hovered_; }
  // What the overlay shows on its hover line ("" when the mouse is over nothing).
  QString hoverText() const;

  // Legend (human blue, robot orange, exoskeleton darker), the hover line and
  // a hint; drawn on top of either view.
  void paintOverlay(QPainter& painter, QSize viewport_px) const;

 private:
  enum class Drag : std::uint8_t { None = 0, Orbit, Pan };

  const ExoScene& scene_;
  Picker picker_;
  OrbitCamera camera_;
  Drag drag_ = Drag::None;
  QPointF last_px_;
  std::optional<QPointF> mouse_px_;
  std::optional<ScenePick> hovered_;
};

}  // namespace seedumi
