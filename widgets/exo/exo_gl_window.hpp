#pragma once
// The 3D hands in OpenGL, drawn straight into a native window (a QOpenGLWindow
// that ExoPanel embeds with QWidget::createWindowContainer). A QOpenGLWidget
// would render into an FBO that Qt then composes with the raster backing store
// into the top-level window every frame: on llvmpipe that composition of the
// whole window cost ~40 ms a frame at 1280x800, the hands ~5 ms. Here a frame
// is the scene, the overlay (legend, hover line) painted on top with QPainter,
// and the swap. Since a window container shows nothing in QWidget::grab(),
// grabImage() renders the same picture into an FBO and reads it back, only
// when asked (screenshots, tests).
// The joint under the mouse comes from an ID render of the pixel under it
// (exact, the mesh not its box), done only while the mouse is over the view.
// Create it only where an OpenGL context can be made (see ExoPanel).
#include <QImage>
#include <QOpenGLWindow>

#include "widgets/exo/exo_gl_renderer.hpp"
#include "widgets/exo/exo_interaction.hpp"

namespace seedumi {

class ExoGlWindow : public QOpenGLWindow {
  Q_OBJECT
 public:
  explicit ExoGlWindow(const ExoScene& scene);
  ~ExoGlWindow() override;

  ExoInteraction& interaction() { return interaction_; }
  // The scene got new poses: re-pick under the mouse and schedule a frame.
  void sceneChanged();
  // The picture the window shows now (3D and overlay), rendered and read back.
  QImage grabImage();
  // Draw calls of the last frame (one per visible link and layer): the bench reports it.
  int lastDrawCalls() const { return renderer_.lastDrawCalls(); }
  // Why the view is blank, when the shaders failed to build; empty otherwise.
  QString failure() const { return failure_; }

 protected:
  void initializeGL() override;
  void paintGL() override;
  bool event(QEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void releaseGl();
  void paintOverlay(QPainter& painter) const;

  const ExoScene& scene_;
  ExoInteraction interaction_;
  ExoGlRenderer renderer_;
  QString failure_;
};

}  // namespace seedumi
