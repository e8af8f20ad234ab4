#pragma once
// The GL side of the 3D hands, independent of the surface it draws on (the
// on-screen window, a screenshot FBO, the 1x1 picking FBO). Every link mesh of
// the hand and of the exoskeleton layer goes to the GPU once: one vertex and
// one index buffer per model, recorded in one VAO per model, a range per link.
// A frame binds a VAO per layer and only sets uniforms between draws.
// Every call needs the context current that initialize() ran in.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QString>

#include "widgets/exo/exo_scene.hpp"
#include "widgets/exo/orbit_camera.hpp"

class QOpenGLFramebufferObject;

namespace seedumi {

class ExoGlRenderer : protected QOpenGLFunctions {
 public:
  explicit ExoGlRenderer(const ExoScene& scene);
  ~ExoGlRenderer();
  ExoGlRenderer(const ExoGlRenderer&) = delete;
  ExoGlRenderer& operator=(const ExoGlRenderer&) = delete;

  // Builds the shaders and uploads the meshes; empty on success, else why not.
  QString initialize();
  // Frees the GL objects (before the context goes away).
  void release();
  bool ready() const { return ready_; }

  // Clears and draws both hands into the bound framebuffer, `framebuffer_px`
  // device pixels showing a view of `viewport_px` logical pixels.
  void draw(const OrbitCamera& camera, QSize viewport_px, QSize framebuffer_px);
  // Draw calls of the last draw() (one per visible link and layer, one per task object).
  int lastDrawCalls() const { return last_draw_calls_; }

  // The link drawn at `pixel` (logical, origin top left): renders link ids for
  // that one pixel into a 1x1 FBO (the same sample point the screen uses) and
  // reads it back. Rebinds `restore_framebuffer` afterwards.
  std::optional<ScenePick> pick(const OrbitCamera& camera, QPointF pixel, QSize viewport_px,
                                double device_pixel_ratio, unsigned restore_framebuffer);

 private:
  struct LinkRange {
    int first_index = 0;  // into the model's index buffer
    int index_count = 0;  // 0: the link has no geometry
  };
  struct GpuModel {
    QOpenGLBuffer vertices{QOpenGLBuffer::VertexBuffer};  // interleaved xyz, normal xyz
    QOpenGLBuffer indices{QOpenGLBuffer::IndexBuffer};
    QOpenGLVertexArrayObject vao;  // not created where VAOs are missing: bind by hand then
    std::vector<LinkRange> links;
  };
  struct Program {
    QOpenGLShaderProgram program;
    int view_proj = -1;
    int model = -1;
    int colour = -1;  // u_colour, or u_id in the id program
    int light = -1;
  };
  enum class Pass : std::uint8_t { Colour = 0, Ids };

  bool build(Program& p, const char* fragment_source);
  void upload(const model::HandModel& model, GpuModel& gpu);
  // The unit box, sphere and cylinder the task objects are drawn from (a range each).
  void uploadShapes();
  void uploadMeshes(const std::vector<const model::TriangleMesh*>& meshes, GpuModel& gpu);
  void bindModel(GpuModel& gpu);
  void unbindModel(GpuModel& gpu);
  void drawLayer(Program& p, Pass pass, HandSide side, HandLayer layer, float alpha);
  // The task objects, opaque; in the id pass as id 0, so they hide what is behind them.
  void drawProps(Program& p, Pass pass);
  void setCommonState();

  const ExoScene& scene_;
  Program colour_;
  Program ids_;
  GpuModel gpu_[2];  // [HandLayer]
  GpuModel shapes_;  // [ShapeKind]
  std::unique_ptr<QOpenGLFramebufferObject> pick_fbo_;
  bool ready_ = false;
  int last_draw_calls_ = 0;
};

}  // namespace seedumi
