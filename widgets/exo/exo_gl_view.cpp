#include "widgets/exo/exo_gl_view.hpp"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QResizeEvent>
#include <QWheelEvent>

#include "widgets/exo/exo_palette.hpp"

namespace seedumi {

// The legend and hover line live in a transparent child widget on top, not
// in paintGL: QWidget::grab() (the studio's screenshots) redirects a QPainter
// opened in paintGL to the grab and then covers it with the GL image.
class ExoGlOverlay : public QWidget {
 public:
  ExoGlOverlay(const ExoInteraction& interaction, QWidget* parent)
      : QWidget(parent), interaction_(interaction) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
  }
  void setMessage(const QString& text) {
    message_ = text;
    update();
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter painter(this);
    if (!message_.isEmpty()) {
      painter.setPen(exo_palette::text());
      painter.drawText(rect(), Qt::AlignCenter, message_);
    }
    interaction_.paintOverlay(painter, size());
  }

 private:
  const ExoInteraction& interaction_;
  QString message_;
};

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
constexpr const char* kFragmentShader = R"(#version 120
varying vec3 v_normal;
uniform vec4 u_colour;
uniform vec3 u_light;
void main() {
  float diffuse = abs(dot(normalize(v_normal), u_light));
  gl_FragColor = vec4(u_colour.rgb * (0.35 + 0.65 * diffuse), u_colour.a);
}
)";

constexpr int kFloatsPerVertex = 6;

}  // namespace

ExoGlView::ExoGlView(const ExoScene& scene, QWidget* parent)
    : QOpenGLWidget(parent), scene_(scene), interaction_(scene) {
  setMouseTracking(true);  // hover names the joint without a button held
  setFocusPolicy(Qt::ClickFocus);
  overlay_ = new ExoGlOverlay(interaction_, this);
}

ExoGlView::~ExoGlView() {
  releaseGl();
}

void ExoGlView::releaseGl() {
  if (!gl_ready_) return;
  makeCurrent();
  for (GpuModel& g : gpu_) {
    g.vertices.destroy();
    g.indices.destroy();
  }
  program_.removeAllShaders();
  doneCurrent();
  gl_ready_ = false;
}

void ExoGlView::sceneChanged() {
  const QString hover = interaction_.hoverText();
  interaction_.repick(size());
  update();
  if (interaction_.hoverText() != hover) overlay_->update();
}

void ExoGlView::resizeEvent(QResizeEvent* event) {
  QOpenGLWidget::resizeEvent(event);
  overlay_->setGeometry(rect());
}

void ExoGlView::repaintAll() {
  update();
  overlay_->update();
}

void ExoGlView::initializeGL() {
  initializeOpenGLFunctions();
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &ExoGlView::releaseGl,
          Qt::DirectConnection);
  if (!program_.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader) ||
      !program_.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader) ||
      !program_.link()) {
    qWarning("ExoGlView: shader build failed: %s", qPrintable(program_.log()));
    overlay_->setMessage(tr("OpenGL shaders failed to build: see the log"));
    return;
  }
  loc_view_proj_ = program_.uniformLocation("u_view_proj");
  loc_model_ = program_.uniformLocation("u_model");
  loc_colour_ = program_.uniformLocation("u_colour");
  loc_light_ = program_.uniformLocation("u_light");
  loc_position_ = program_.attributeLocation("a_position");
  loc_normal_ = program_.attributeLocation("a_normal");
  upload(scene_.model(HandLayer::Hand), gpu_[0]);
  upload(scene_.model(HandLayer::Exo), gpu_[1]);
  gl_ready_ = true;
}

void ExoGlView::upload(const model::HandModel& model, GpuModel& gpu) {
  std::vector<float> interleaved;
  std::vector<std::uint32_t> indices;
  gpu.links.clear();
  for (const model::ModelLink& link : model.links()) {
    const auto base = static_cast<std::uint32_t>(interleaved.size() / kFloatsPerVertex);
    const model::TriangleMesh& m = link.mesh;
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
}

void ExoGlView::drawLayer(HandSide side, HandLayer layer, float alpha) {
  GpuModel& gpu = gpu_[static_cast<int>(layer)];
  const auto& world = scene_.linkWorld(side, layer);
  const QColor c = exo_palette::side(side, layer);
  program_.setUniformValue(loc_colour_,
                           QVector4D(static_cast<float>(c.redF()), static_cast<float>(c.greenF()),
                                     static_cast<float>(c.blueF()), alpha));
  gpu.vertices.bind();
  gpu.indices.bind();
  const int stride = kFloatsPerVertex * static_cast<int>(sizeof(float));
  program_.enableAttributeArray(loc_position_);
  program_.enableAttributeArray(loc_normal_);
  program_.setAttributeBuffer(loc_position_, GL_FLOAT, 0, 3, stride);
  program_.setAttributeBuffer(loc_normal_, GL_FLOAT, 3 * sizeof(float), 3, stride);
  for (std::size_t i = 0; i < gpu.links.size() && i < world.size(); ++i) {
    const LinkRange& r = gpu.links[i];
    if (r.index_count == 0) continue;
    const auto m = world[i].to_column_major_4x4();
    glUniformMatrix4fv(loc_model_, 1, GL_FALSE, m.data());
    glDrawElements(GL_TRIANGLES, r.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(r.first_index) *
                                                 sizeof(std::uint32_t)));
    ++last_draw_calls_;
  }
  program_.disableAttributeArray(loc_position_);
  program_.disableAttributeArray(loc_normal_);
  gpu.indices.release();
  gpu.vertices.release();
}

void ExoGlView::paintGL() {
  last_draw_calls_ = 0;
  const QColor bg = exo_palette::background();
  glClearColor(static_cast<float>(bg.redF()), static_cast<float>(bg.greenF()),
               static_cast<float>(bg.blueF()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (gl_ready_) {
    // QPainter (the overlay) leaves its own state behind: set ours every frame.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    // Every mesh winds counter-clockwise seen from outside (tested in core):
    // culling halves what llvmpipe rasterizes and keeps the see-through hand
    // from showing its own far side.
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    program_.bind();
    const OrbitCamera& cam = interaction_.camera();
    program_.setUniformValue(loc_view_proj_, cam.projection(size()) * cam.view());
    program_.setUniformValue(loc_light_, (cam.eye() - cam.target()).normalized());

    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    if (scene_.visible(HandSide::Robot)) {
      drawLayer(HandSide::Robot, HandLayer::Hand, 1.0f);
      drawLayer(HandSide::Robot, HandLayer::Exo, 1.0f);
    }
    if (scene_.visible(HandSide::Human)) {
      // See-through on top of the robot: blend and test depth without writing
      // it, so overlapping human links all show.
      glEnable(GL_BLEND);
      // Destination alpha stays 1: the widget's framebuffer is composited as
      // premultiplied, and a translucent alpha there would tint the window.
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
      glDepthMask(GL_FALSE);
      drawLayer(HandSide::Human, HandLayer::Exo, exo_palette::kHumanExoAlpha);
      drawLayer(HandSide::Human, HandLayer::Hand, exo_palette::kHumanHandAlpha);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
    }
    program_.release();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
  }
}

void ExoGlView::mousePressEvent(QMouseEvent* event) {
  if (interaction_.mousePress(*event)) repaintAll();
}

void ExoGlView::mouseMoveEvent(QMouseEvent* event) {
  if (interaction_.mouseMove(*event, size())) repaintAll();
}

void ExoGlView::mouseReleaseEvent(QMouseEvent* event) {
  if (interaction_.mouseRelease(*event)) repaintAll();
}

void ExoGlView::wheelEvent(QWheelEvent* event) {
  if (interaction_.wheel(*event)) {
    interaction_.repick(size());
    repaintAll();
  }
  event->accept();
}

void ExoGlView::leaveEvent(QEvent* event) {
  if (interaction_.leave()) repaintAll();
  QOpenGLWidget::leaveEvent(event);
}

}  // namespace seedumi
