#pragma once
// The software fallback of the 3D hands view, for platforms without OpenGL
// (QT_QPA_PLATFORM=offscreen, broken drivers): QPainter draws each hand as a
// skeleton (link origin to link origin, plus the fingertips) with every
// link's bounding box as a wireframe; same camera, same colours, same hover.
#include <QWidget>

#include "widgets/exo/exo_interaction.hpp"

namespace seedumi {

class ExoSketchView : public QWidget {
  Q_OBJECT
 public:
  explicit ExoSketchView(const ExoScene& scene, QWidget* parent = nullptr);

  ExoInteraction& interaction() { return interaction_; }
  void sceneChanged();

  QSize sizeHint() const override { return {420, 360}; }
  QSize minimumSizeHint() const override { return {160, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void paintHand(QPainter& painter, HandSide side) const;
  void paintProps(QPainter& painter) const;  // task objects: wireframe boxes in their colour

  const ExoScene& scene_;
  ExoInteraction interaction_;
};

}  // namespace seedumi
