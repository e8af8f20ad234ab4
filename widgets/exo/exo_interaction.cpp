#include "widgets/exo/exo_interaction.hpp"

#include <algorithm>

#include <QFontMetrics>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include "widgets/exo/exo_palette.hpp"

namespace seedumi {

ExoInteraction::ExoInteraction(const ExoScene& scene) : scene_(scene) {
  picker_ = [this](QPointF pixel, QSize viewport_px) {
    return scene_.pick(camera_.ray(pixel, viewport_px));
  };
  camera_.frame(scene_.frameBounds());
}

void ExoInteraction::resetCamera(QSize viewport_px) {
  camera_ = OrbitCamera{};
  camera_.frame(scene_.frameBounds());
  drag_ = Drag::None;
  repick(viewport_px);
}

bool ExoInteraction::mouseDoubleClick(const QMouseEvent& event, QSize viewport_px) {
  if (event.button() != Qt::LeftButton) return false;
  resetCamera(viewport_px);
  return true;
}

bool ExoInteraction::keyPress(const QKeyEvent& event, QSize viewport_px) {
  if (event.key() != Qt::Key_Home) return false;
  resetCamera(viewport_px);
  return true;
}

bool ExoInteraction::mousePress(const QMouseEvent& event) {
  if (event.button() == Qt::LeftButton) {
    drag_ = Drag::Orbit;
  } else if (event.button() == Qt::RightButton || event.button() == Qt::MiddleButton) {
    drag_ = Drag::Pan;
  } else {
    return false;
  }
  last_px_ = event.position();
  return false;
}

bool ExoInteraction::mouseMove(const QMouseEvent& event, QSize viewport_px) {
  const QPointF delta = event.position() - last_px_;
  last_px_ = event.position();
  mouse_px_ = event.position();
  if (drag_ == Drag::Orbit && (event.buttons() & Qt::LeftButton)) {
    camera_.orbit(delta);
  } else if (drag_ == Drag::Pan && (event.buttons() & (Qt::RightButton | Qt::MiddleButton))) {
    camera_.pan(delta, viewport_px);
  }
  repick(viewport_px);
  return true;
}

bool ExoInteraction::mouseRelease(const QMouseEvent& event) {
  if (event.buttons() == Qt::NoButton) drag_ = Drag::None;
  return false;
}

bool ExoInteraction::wheel(const QWheelEvent& event) {
  const double steps = event.angleDelta().y() / 120.0;
  if (steps == 0.0) return false;
  camera_.zoom(steps);
  return true;
}

bool ExoInteraction::leave() {
  mouse_px_.reset();
  const bool had = hovered_.has_value();
  hovered_.reset();
  return had;
}

void ExoInteraction::repick(QSize viewport_px) {
  hovered_.reset();
  if (mouse_px_) hovered_ = picker_(*mouse_px_, viewport_px);
}

QString ExoInteraction::hoverText() const {
  return hovered_ ? QString::fromStdString(scene_.describe(*hovered_)) : QString();
}

void ExoInteraction::paintOverlay(QPainter& painter, QSize viewport_px) const {
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing);
  const QFontMetrics fm(painter.font());
  const int line = fm.height();
  int x = 8;
  const int y = 8;
  auto swatch = [&](const QColor& colour, const QString& text) {
    painter.fillRect(QRect(x, y + 2, line - 4, line - 4), colour);
    x += line;
    painter.setPen(exo_palette::text());
    painter.drawText(QPoint(x, y + fm.ascent()), text);
    x += fm.horizontalAdvance(text) + 14;
  };
  swatch(exo_palette::human(HandLayer::Hand), QObject::tr("human"));
  swatch(exo_palette::robot(HandLayer::Hand), QObject::tr("robot"));
  swatch(exo_palette::human(HandLayer::Exo), QObject::tr("exo (human)"));
  swatch(exo_palette::robot(HandLayer::Exo), QObject::tr("exo (robot)"));
  if (!scene_.props().caption.empty()) {
    painter.setPen(exo_palette::text());
    painter.drawText(QPoint(8, y + line + fm.ascent()),
                     QString::fromStdString(scene_.props().caption));
  }
  if (!scene_.visible(HandSide::Human) && !scene_.visible(HandSide::Robot)) {
    painter.setPen(exo_palette::text());
    painter.drawText(QRect(QPoint(0, 0), viewport_px), Qt::AlignCenter,
                     QObject::tr("No joint data yet"));
  }
  const QString hover = hoverText();
  // Elided rather than clipped in a narrow dock.
  const QString hint = fm.elidedText(
      QObject::tr("drag: orbit   wheel: zoom   right drag: pan   Home or double-click: reset"),
      Qt::ElideRight, std::max(0, viewport_px.width() - 16));
  const int bottom = viewport_px.height() - 8;
  if (!hover.isEmpty()) {
    const QRect box(4, bottom - 2 * line - 6, fm.horizontalAdvance(hover) + 12, line + 4);
    painter.fillRect(box, exo_palette::overlay_background());
    painter.setPen(exo_palette::text());
    painter.drawText(box.adjusted(6, 2, -6, -2), Qt::AlignVCenter | Qt::AlignLeft, hover);
  }
  painter.setPen(exo_palette::hint_text());
  painter.drawText(QPoint(8, bottom - fm.descent()), hint);
  painter.restore();
}

}  // namespace seedumi
