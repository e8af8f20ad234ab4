#pragma once
// Shared by the 3D hands tests: a fixed pose source, the model from the
// source tree, and pixel checks by hue (shading and translucency change the
// exact colour, not its hue).
#include <QColor>
#include <QCoreApplication>
#include <QImage>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QWidget>
#include <QWindow>

#include "widgets/exo/exo_interaction.hpp"
#include "widgets/exo/exo_panel.hpp"
#include "widgets/exo/orbit_camera.hpp"

namespace seedumi::test {

class FixedPoses final : public HandPoseSource {
 public:
  HandPoses value;
  HandPoses poses() const override { return value; }
};

inline std::shared_ptr<const ExoModels> source_tree_models() {
  return ExoModels::load(std::filesystem::path(SEEDUMI_SOURCE_DIR) / "resources" / "hand");
}

// Human blue (hue ~205) and robot orange (hue ~28), also when shaded or see-through.
inline bool bluish(QRgb p) {
  const QColor c(p);
  return c.hsvSaturation() > 45 && c.hsvHue() >= 185 && c.hsvHue() <= 225;
}
inline bool orangeish(QRgb p) {
  const QColor c(p);
  return c.hsvSaturation() > 90 && c.hsvHue() >= 15 && c.hsvHue() <= 40;
}
// Task-object green (hue ~120), a colour neither hand has.
inline bool greenish(QRgb p) {
  const QColor c(p);
  return c.hsvSaturation() > 90 && c.hsvHue() >= 100 && c.hsvHue() <= 140;
}
// A green box of `half_m` beside the hands, as the studio's task scene adapter would send it.
inline SceneShape green_box(model::Vec3 centre_m, double half_m = 0.03) {
  SceneShape s;
  s.kind = ShapeKind::Box;
  s.half_extent_m = {half_m, half_m, half_m};
  s.pose.translation = centre_m;
  s.rgba = {0.1f, 0.75f, 0.15f, 1.0f};
  s.name = "test_box";
  return s;
}
// Where a point of the view's frame shows on the view.
inline QPointF project_px(ExoPanel& panel, const model::Vec3& p) {
  const QVector3D w(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
  return *panel.interaction().camera().project(w, panel.view()->size());
}
template <typename Pred>
int count_pixels(const QImage& image, Pred pred) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) n += pred(image.pixel(x, y)) ? 1 : 0;
  }
  return n;
}
inline int differing_pixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return a.width() * a.height();
  int n = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) n += a.pixel(x, y) != b.pixel(x, y) ? 1 : 0;
  }
  return n;
}

// Where a link's box centre shows on the view, for the given side and layer.
inline QPointF link_centre_px(ExoPanel& panel, HandSide side, HandLayer layer, const char* link) {
  const model::HandModel& m = panel.scene().model(layer);
  const std::size_t i = *m.link_index(link);
  const model::Vec3 c = panel.scene().linkWorld(side, layer)[i].apply(m.links()[i].bounds.centre());
  const QVector3D w(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
  return *panel.interaction().camera().project(w, panel.view()->size());
}

// Events go to the panel's input target: the GL window or the sketch widget.
inline QPointF to_global(QObject* target, QPointF pos) {
  if (auto* w = qobject_cast<QWidget*>(target)) return w->mapToGlobal(pos);
  if (auto* win = qobject_cast<QWindow*>(target)) return win->mapToGlobal(pos.toPoint());
  return pos;
}

inline void send_mouse(QObject* target, QEvent::Type type, QPointF pos, Qt::MouseButton button,
                       Qt::MouseButtons held) {
  QMouseEvent e(type, pos, to_global(target, pos), button, held, Qt::NoModifier);
  QCoreApplication::sendEvent(target, &e);
}

inline void drag(QObject* target, QPointF from, QPointF to, Qt::MouseButton button) {
  send_mouse(target, QEvent::MouseButtonPress, from, button, button);
  for (int i = 1; i <= 5; ++i) {
    send_mouse(target, QEvent::MouseMove, from + (to - from) * (i / 5.0), Qt::NoButton, button);
  }
  send_mouse(target, QEvent::MouseButtonRelease, to, button, Qt::NoButton);
}

inline void send_key(QObject* target, int key) {
  QKeyEvent press(QEvent::KeyPress, key, Qt::NoModifier);
  QCoreApplication::sendEvent(target, &press);
}

// The camera after orbit, zoom and pan, then Home (or a double-click) must be
// the start-up camera again.
struct CameraState {
  float yaw_rad, pitch_rad, distance_m;
  QVector3D target;
  explicit CameraState(const OrbitCamera& c)
      : yaw_rad(c.yawRad()),
        pitch_rad(c.pitchRad()),
        distance_m(c.distanceM()),
        target(c.target()) {}
  bool operator==(const CameraState& o) const {
    return yaw_rad == o.yaw_rad && pitch_rad == o.pitch_rad && distance_m == o.distance_m &&
           target == o.target;
  }
};

inline void move_camera_away(ExoPanel& panel) {
  drag(panel.inputTarget(), QPointF(300, 200), QPointF(380, 240), Qt::LeftButton);
  drag(panel.inputTarget(), QPointF(300, 200), QPointF(340, 220), Qt::RightButton);
  QWheelEvent wheel(QPointF(300, 200), to_global(panel.inputTarget(), QPointF(300, 200)), QPoint(),
                    QPoint(0, 240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QCoreApplication::sendEvent(panel.inputTarget(), &wheel);
}

}  // namespace seedumi::test
