#include "widgets/exo/exo_gl_renderer.hpp"

#include <cmath>

#include <QMatrix4x4>
#include <QOpenGLFramebufferObject>
#include <QVector4D>

#include "widgets/exo/exo_palette.hpp"

namespace seedumi {
namespace {

// GLSL 1.20: runs on the compatibility contexts Qt asks for by default, and on llvmpipe.
constexpr const char* kVertexShader = R"(#version 120
attribute vec3 a_position;
attribute vec3 a_normal;
uniform mat4 u_view_proj;
uniform mat4 u_model;
varying vec3 v_normal;
void main() {
  v_normal = mat3(u_model) * a_normal;
  gl_Position = u_view_proj * u_model * vec4(a_position, 1.0);
}
)";

// A headlight, two-sided (abs) so inside faces of open meshes are lit too.
constexpr const char* kColourShader = R"(#version 120
varying vec3 v_normal;
uniform vec4 u_colour;
uniform vec3 u_light;
void main() {
  float diffuse = abs(dot(normalize(v_normal), u_light));
  gl_FragColor = vec4(u_colour.rgb * (0.35 + 0.65 * diffuse), u_colour.a);
}
)";

// The link id, flat: k / 255 stores exactly k in an 8-bit channel.
constexpr const char* kIdShader = R"(#version 120
varying vec3 v_normal;
uniform vec4 u_colour;
void main() {
  gl_FragColor = u_colour;
}
)";

constexpr int kFloatsPerVertex = 6;
// Fixed attribute slots in both programs, so one VAO per model serves both passes.
constexpr int kPositionSlot = 0;
constexpr int kNormalSlot = 1;

// Id colour: link + 1 in red (low byte) and green (high byte), side and layer in blue; 0 = nothing.
QVector4D id_colour(HandSide side, HandLayer layer, std::size_t link) {
  const auto id = static_cast<unsigned>(link + 1);
  const auto which =
      static_cast<unsigned>(2 * static_cast<int>(side) + static_cast<int>(layer) + 1);
  return QVector4D(static_cast<float>(id & 0xffu) / 255.0f,
                   static_cast<float>((id >> 8) & 0xffu) / 255.0f,
                   static_cast<float>(which) / 255.0f, 1.0f);
}

}  // namespace

ExoGlRenderer::ExoGlRenderer(const ExoScene& scene) : scene_(scene) {}

ExoGlRenderer::~ExoGlRenderer() = default;

bool ExoGlRenderer::build(Program& p, const char* fragment_source) {
  p.program.bindAttributeLocation("a_position", kPositionSlot);
  p.program.bindAttributeLocation("a_normal", kNormalSlot);
  if (!p.program.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader) ||
      !p.program.addShaderFromSourceCode(QOpenGLShader::Fragment, fragment_source) ||
      !p.program.link()) {
    return false;
  }
  p.view_proj = p.program.uniformLocation("u_view_proj");
  p.model = p.program.uniformLocation("u_model");
  p.colour = p.program.uniformLocation("u_colour");
  p.light = p.program.uniformLocation("u_light");
  return true;
}

QString ExoGlRenderer::initialize() {
  initializeOpenGLFunctions();
  if (!build(colour_, kColourShader)) return colour_.program.log();
  if (!build(ids_, kIdShader)) return ids_.program.log();
  upload(scene_.model(HandLayer::Hand), gpu_[0]);
  upload(scene_.model(HandLayer::Exo), gpu_[1]);
  uploadShapes();
  pick_fbo_ =
      std::make_unique<QOpenGLFramebufferObject>(QSize(1, 1), QOpenGLFramebufferObject::Depth);
  ready_ = true;
  return {};
}

void ExoGlRenderer::release() {
  for (GpuModel* g : {&gpu_[0], &gpu_[1], &shapes_}) {
    g->vao.destroy();
    g->vertices.destroy();
    g->indices.destroy();
  }
  pick_fbo_.reset();
  colour_.program.removeAllShaders();
  ids_.program.removeAllShaders();
  ready_ = false;
}

void ExoGlRenderer::upload(const model::HandModel& model, GpuModel& gpu) {
  std::vector<const model::TriangleMesh*> meshes;
  for (const model::ModelLink& link : model.links()) meshes.push_back(&link.mesh);
  uploadMeshes(meshes, gpu);
}

void ExoGlRenderer::uploadShapes() {
  // Unit sizes: a frame scales each to its object (half extents of 1).
  static const model::TriangleMesh box = model::make_box({2.0, 2.0, 2.0});
  static const model::TriangleMesh sphere = model::make_sphere(1.0, 20, 12);
  static const model::TriangleMesh cylinder = model::make_cylinder(1.0, 2.0, 24);
  uploadMeshes({&box, &sphere, &cylinder}, shapes_);  // in ShapeKind order
}

void ExoGlRenderer::uploadMeshes(const std::vector<const model::TriangleMesh*>& meshes,
                                 GpuModel& gpu) {
  std::vector<float> interleaved;
  std::vector<std::uint32_t> indices;
  gpu.links.clear();
  for (const model::TriangleMesh* mesh : meshes) {
    const auto base = static_cast<std::uint32_t>(interleaved.size() / kFloatsPerVertex);
    const model::TriangleMesh& m = *mesh;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      interleaved.insert(interleaved.end(),
                         {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2],
                          m.normals[3 * v], m.normals[3 * v + 1], m.normals[3 * v + 2]});
    }
    gpu.links.push_back({static_cast<int>(indices.size()), static_cast<int>(m.indices.size())});
    for (std::uint32_t i : m.indices) indices.push_back(base + i);
  }
  gpu.vertices.create();
  gpu.vertices.bind();
  gpu.vertices.allocate(interleaved.data(), static_cast<int>(interleaved.size() * sizeof(float)));
  gpu.vertices.release();
  gpu.indices.create();
  gpu.indices.bind();
  gpu.indices.allocate(indices.data(), static_cast<int>(indices.size() * sizeof(std::uint32_t)));
  gpu.indices.release();
  // Record the attribute layout and the index buffer once; a frame then binds the VAO only.
  if (gpu.vao.create()) {
    gpu.vao.bind();
    gpu.vertices.bind();
    gpu.indices.bind();
    const int stride = kFloatsPerVertex * static_cast<int>(sizeof(float));
    glEnableVertexAttribArray(kPositionSlot);
    glEnableVertexAttribArray(kNormalSlot);
    glVertexAttribPointer(kPositionSlot, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glVertexAttribPointer(kNormalSlot, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    gpu.vao.release();
    gpu.vertices.release();
    gpu.indices.release();
  }
}

void ExoGlRenderer::bindModel(GpuModel& gpu) {
  if (gpu.vao.isCreated()) {
    gpu.vao.bind();
    return;
  }
  gpu.vertices.bind();
  gpu.indices.bind();
  const int stride = kFloatsPerVertex * static_cast<int>(sizeof(float));
  glEnableVertexAttribArray(kPositionSlot);
  glEnableVertexAttribArray(kNormalSlot);
  glVertexAttribPointer(kPositionSlot, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glVertexAttribPointer(kNormalSlot, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));
}

void ExoGlRenderer::unbindModel(GpuModel& gpu) {
  if (gpu.vao.isCreated()) {
    gpu.vao.release();
    return;
  }
  glDisableVertexAttribArray(kPositionSlot);
  glDisableVertexAttribArray(kNormalSlot);
  gpu.indices.release();
  gpu.vertices.release();
}

void ExoGlRenderer::drawLayer(Program& p, Pass pass, HandSide side, HandLayer layer, float alpha) {
  GpuModel& gpu = gpu_[static_cast<int>(layer)];
  const auto& world = scene_.linkWorld(side, layer);
  if (pass == Pass::Colour) {
    const QColor c = exo_palette::side(side, layer);
    p.program.setUniformValue(
        p.colour, QVector4D(static_cast<float>(c.redF()), static_cast<float>(c.greenF()),
                            static_cast<float>(c.blueF()), alpha));
  }
  bindModel(gpu);
  for (std::size_t i = 0; i < gpu.links.size() && i < world.size(); ++i) {
    const LinkRange& r = gpu.links[i];
    if (r.index_count == 0) continue;
    if (pass == Pass::Ids) p.program.setUniformValue(p.colour, id_colour(side, layer, i));
    const auto m = world[i].to_column_major_4x4();
    glUniformMatrix4fv(p.model, 1, GL_FALSE, m.data());
    glDrawElements(GL_TRIANGLES, r.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first_index) *
                                                 sizeof(std::uint32_t)));
    ++last_draw_calls_;
  }
  unbindModel(gpu);
}

void ExoGlRenderer::drawProps(Program& p, Pass pass) {
  const SceneProps& props = scene_.props();
  if (props.empty()) return;
  if (pass == Pass::Ids) p.program.setUniformValue(p.colour, QVector4D(0, 0, 0, 0));
  bindModel(shapes_);
  for (const SceneShape& shape : props.shapes) {
    const LinkRange& r = shapes_.links[static_cast<std::size_t>(shape.kind)];
    if (r.index_count == 0) continue;
    const model::Vec3& h = shape.half_extent_m;
    const QVector3D scale =
        shape.kind == ShapeKind::Box      ? QVector3D(float(h[0]), float(h[1]), float(h[2]))
        : shape.kind == ShapeKind::Sphere ? QVector3D(float(h[0]), float(h[0]), float(h[0]))
                                          : QVector3D(float(h[0]), float(h[0]), float(h[2]));
    QMatrix4x4 m(shape.pose.to_column_major_4x4().data());
    m = m.transposed();  // QMatrix4x4(const float*) reads row-major
    m.scale(scale);
    if (pass == Pass::Colour)
      p.program.setUniformValue(p.colour,
                                QVector4D(shape.rgba[0], shape.rgba[1], shape.rgba[2], 1.0f));
    // Scaling along the shape's own axes keeps the normals of these primitives pointing the
    // same way, so the shader's mat3(u_model) still lights them.
    p.program.setUniformValue(p.model, m);
    glDrawElements(GL_TRIANGLES, r.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first_index) *
                                                 sizeof(std::uint32_t)));
    ++last_draw_calls_;
  }
  unbindModel(shapes_);
}

void ExoGlRenderer::setCommonState() {
  // The overlay's QPainter shares the context and leaves its own state behind.
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  // Every mesh winds counter-clockwise seen from outside (tested in core):
  // culling halves what llvmpipe rasterizes and keeps the see-through hand
  // from showing its own far side.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
}

void ExoGlRenderer::draw(const OrbitCamera& camera, QSize viewport_px, QSize framebuffer_px) {
  last_draw_calls_ = 0;
  glViewport(0, 0, framebuffer_px.width(), framebuffer_px.height());
  const QColor bg = exo_palette::background();
  glClearColor(static_cast<float>(bg.redF()), static_cast<float>(bg.greenF()),
               static_cast<float>(bg.blueF()), 1.0f);
  setCommonState();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!ready_) return;
  Program& p = colour_;
  p.program.bind();
  p.program.setUniformValue(p.view_proj, camera.projection(viewport_px) * camera.view());
  p.program.setUniformValue(p.light, (camera.eye() - camera.target()).normalized());
  drawProps(p, Pass::Colour);
  if (scene_.visible(HandSide::Robot)) {
    drawLayer(p, Pass::Colour, HandSide::Robot, HandLayer::Hand, 1.0f);
    drawLayer(p, Pass::Colour, HandSide::Robot, HandLayer::Exo, 1.0f);
  }
  if (scene_.visible(HandSide::Human)) {
    // See-through on top of the robot: blend and test depth without writing
    // it, so overlapping human links all show.
    glEnable(GL_BLEND);
    // Destination alpha stays 1, so a read-back (screenshot) is opaque.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDepthMask(GL_FALSE);
    drawLayer(p, Pass::Colour, HandSide::Human, HandLayer::Exo, exo_palette::kHumanExoAlpha);
    drawLayer(p, Pass::Colour, HandSide::Human, HandLayer::Hand, exo_palette::kHumanHandAlpha);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  p.program.release();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
}

std::optional<ScenePick> ExoGlRenderer::pick(const OrbitCamera& camera, QPointF pixel,
                                             QSize viewport_px, double device_pixel_ratio,
                                             unsigned restore_framebuffer) {
  if (!ready_ || viewport_px.isEmpty()) return std::nullopt;
  const double fb_w = std::round(viewport_px.width() * device_pixel_ratio);
  const double fb_h = std::round(viewport_px.height() * device_pixel_ratio);
  const double ix = std::floor(pixel.x() * device_pixel_ratio);
  const double iy = fb_h - 1.0 - std::floor(pixel.y() * device_pixel_ratio);  // GL: bottom up
  if (ix < 0 || iy < 0 || ix >= fb_w || iy >= fb_h) return std::nullopt;
  // The centre of that pixel in normalised device coordinates, scaled up so
  // that one pixel fills the 1x1 target: the rasterizer samples the same point.
  const auto cx = static_cast<float>(2.0 * (ix + 0.5) / fb_w - 1.0);
  const auto cy = static_cast<float>(2.0 * (iy + 0.5) / fb_h - 1.0);
  QMatrix4x4 zoom;
  zoom.scale(static_cast<float>(fb_w), static_cast<float>(fb_h), 1.0f);
  zoom.translate(-cx, -cy, 0.0f);
  const QMatrix4x4 view_proj = camera.projection(viewport_px) * camera.view();

  pick_fbo_->bind();
  glViewport(0, 0, 1, 1);
  glClearColor(0, 0, 0, 0);
  setCommonState();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  Program& p = ids_;
  p.program.bind();
  p.program.setUniformValue(p.view_proj, zoom * view_proj);
  // Every layer opaque, depth written: the nearest surface under the mouse wins,
  // the one drawn on top (the see-through human hand over the robot's).
  drawProps(p, Pass::Ids);
  for (HandSide side : {HandSide::Robot, HandSide::Human}) {
    if (!scene_.visible(side)) continue;
    for (HandLayer layer : {HandLayer::Hand, HandLayer::Exo})
      drawLayer(p, Pass::Ids, side, layer, 1);
  }
  p.program.release();
  std::uint8_t rgba[4] = {0, 0, 0, 0};
  float depth = 1.0f;
  glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  glReadPixels(0, 0, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glBindFramebuffer(GL_FRAMEBUFFER, restore_framebuffer);

  const unsigned id = rgba[0] | (static_cast<unsigned>(rgba[1]) << 8);
  const int which = static_cast<int>(rgba[2]) - 1;
  if (id == 0 || which < 0 || which > 3) return std::nullopt;
  const auto side = static_cast<HandSide>(which / 2);
  const auto layer = static_cast<HandLayer>(which % 2);
  const std::size_t link = id - 1;
  if (link >= scene_.model(layer).links().size()) return std::nullopt;
  // Back from the depth buffer to the world: metres from the eye.
  const QVector4D ndc(cx, cy, 2.0f * depth - 1.0f, 1.0f);
  const QVector4D world = view_proj.inverted() * ndc;
  const double distance_m = (world.toVector3D() / world.w() - camera.eye()).length();
  return scene_.makePick(side, layer, link, distance_m);
}

}  // namespace seedumi
