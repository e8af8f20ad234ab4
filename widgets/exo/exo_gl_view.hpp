#pragma once
// The 3D hands in OpenGL: every link mesh of the hand and of the exoskeleton
// layer goes to the GPU once (one vertex and one index buffer per model, a
// range per link); a frame only sets each link's transform and draws its
// range, robot hand opaque, human hand translucent on top.
// Create it only where an OpenGL context can be made (see ExoPanel).
#include <cstdint>
#include <vector>

#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLWidget>

#include "widgets/exo/exo_interaction.hpp"

namespace seedumi {

class ExoGlOverlay;

class ExoGlView : public QOpenGLWidget, protected QOpenGLFunctions {
  Q_OBJECT
 public:
  explicit ExoGlView(const ExoScene& scene, QWidget* parent = nullptr);
  ~ExoGlView() override;

  ExoInteraction& interaction() { return interaction_; }
  // The scene got new poses: re-pick under the mouse and repaint.
  void sceneChanged();
  // Draw calls of the last frame (one per visible link and layer): the bench reports it.
  int lastDrawCalls() const { return last_draw_calls_; }

  QSize sizeHint() const override { return {420, 360}; }
  QSize minimumSizeHint() const override { return {160, 160}; }

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct LinkRange {
    int first_index = 0;  // into the model's index buffer
    int index_count = 0;  // 0: the link has no geometry
  };
  struct GpuModel {
    QOpenGLBuffer vertices{QOpenGLBuffer::VertexBuffer};  // interleaved xyz, normal xyz
    QOpenGLBuffer indices{QOpenGLBuffer::IndexBuffer};
    std::vector<LinkRange> links;
  };
  void upload(const model::HandModel& model, GpuModel& gpu);
  void drawLayer(HandSide side, HandLayer layer, float alpha);
  void releaseGl();
  void repaintAll();  // the GL image and the overlay on top

  const ExoScene& scene_;
  ExoInteraction interaction_;
  ExoGlOverlay* overlay_ = nullptr;
  QOpenGLShaderProgram program_;
  GpuModel gpu_[2];  // [HandLayer]
  bool gl_ready_ = false;
  int last_draw_calls_ = 0;
  int loc_view_proj_ = -1;
  int loc_model_ = -1;
  int loc_colour_ = -1;
  int loc_light_ = -1;
  int loc_position_ = -1;
  int loc_normal_ = -1;
};

}  // namespace seedumi
