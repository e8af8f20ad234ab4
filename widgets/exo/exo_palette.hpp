#pragma once
// Colours of the 3D hands view: the studio's human blue and robot orange
// (trace_colors), a darker shade of each for the exoskeleton layer.
#include <QColor>

#include "widgets/exo/exo_scene.hpp"
#include "widgets/trace_colors.hpp"

namespace seedumi::exo_palette {

inline QColor human(HandLayer layer) {
  const QColor c = trace_colors::human();
  return layer == HandLayer::Hand ? c : c.darker(180);
}
inline QColor robot(HandLayer layer) {
  const QColor c = trace_colors::robot();
  return layer == HandLayer::Hand ? c : c.darker(170);
}
inline QColor side(HandSide s, HandLayer layer) {
  return s == HandSide::Human ? human(layer) : robot(layer);
}
// The human hand is drawn see-through so the robot hand inside it stays visible.
inline constexpr float kHumanHandAlpha = 0.45f;
inline constexpr float kHumanExoAlpha = 0.7f;

inline QColor background() {
  return QColor(0xf4, 0xf5, 0xf7);
}
inline QColor text() {
  return QColor(0x20, 0x20, 0x20);
}
inline QColor hint_text() {
  return QColor(0x70, 0x70, 0x70);
}
inline QColor overlay_background() {
  return QColor(255, 255, 255, 215);
}

}  // namespace seedumi::exo_palette
