#include "widgets/exo/exo_gl_window.hpp"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QPainter>
#include <QWheelEvent>

#include "widgets/exo/exo_palette.hpp"

namespace seedumi {

ExoGlWindow::ExoGlWindow(const ExoScene& scene)
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate),
      scene_(scene),
      interaction_(scene),
      renderer_(scene) {
  QSurfaceFormat format = requestedFormat();
  format.setDepthBufferSize(24);
  format.setSamples(0);  // multisampling multiplies llvmpipe's fill cost
  setFormat(format);
  // Exact picking: the link id drawn at the mouse's pixel. Before the first
  // expose there is no context and nothing on screen to point at.
  interaction_.setPicker([this](QPointF pixel, QSize viewport_px) -> std::optional<ScenePick> {
    if (!renderer_.ready() || !isExposed()) return std::nullopt;
    makeCurrent();
    return renderer_.pick(interaction_.camera(), pixel, viewport_px, devicePixelRatio(),
                          defaultFramebufferObject());
  });
}

ExoGlWindow::~ExoGlWindow() {
  releaseGl();
}

void ExoGlWindow::releaseGl() {
  if (!renderer_.ready() || context() == nullptr) return;
  makeCurrent();
  renderer_.release();
  doneCurrent();
}

void ExoGlWindow::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &ExoGlWindow::releaseGl,
          Qt::DirectConnection);
  const QString error = renderer_.initialize();
  if (!error.isEmpty()) {
    qWarning("ExoGlWindow: shader build failed: %s", qPrintable(error));
    failure_ = tr("OpenGL shaders failed to build: see the log");
  }
}

void ExoGlWindow::paintOverlay(QPainter& painter) const {
  if (!failure_.isEmpty()) {
    painter.setPen(exo_palette::text());
    painter.drawText(QRect(QPoint(0, 0), size()), Qt::AlignCenter, failure_);
  }
  interaction_.paintOverlay(painter, size());
}

void ExoGlWindow::paintGL() {
  renderer_.draw(interaction_.camera(), size(), size() * devicePixelRatio());
  QPainter painter(this);
  paintOverlay(painter);
}

QImage ExoGlWindow::grabImage() {
  if (context() == nullptr || size().isEmpty()) return {};
  makeCurrent();
  const double dpr = devicePixelRatio();
  QOpenGLFramebufferObject fbo(size() * dpr, QOpenGLFramebufferObject::Depth);
  fbo.bind();
  renderer_.draw(interaction_.camera(), size(), fbo.size());
  QImage image = fbo.toImage().convertToFormat(QImage::Format_RGB32);
  fbo.release();
  QOpenGLFramebufferObject::bindDefault();
  image.setDevicePixelRatio(dpr);
  QPainter painter(&image);
  paintOverlay(painter);
  return image;
}

void ExoGlWindow::sceneChanged() {
  interaction_.repick(size());
  update();
}

bool ExoGlWindow::event(QEvent* event) {
  // QWindow has no leaveEvent(): the hover line goes when the mouse does.
  if (event->type() == QEvent::Leave && interaction_.leave()) update();
  return QOpenGLWindow::event(event);
}

void ExoGlWindow::mousePressEvent(QMouseEvent* event) {
  // Take the keyboard, so Home reaches this window inside the container.
  requestActivate();
  if (interaction_.mousePress(*event)) update();
}

void ExoGlWindow::mouseDoubleClickEvent(QMouseEvent* event) {
  if (interaction_.mouseDoubleClick(*event, size())) update();
}

void ExoGlWindow::mouseMoveEvent(QMouseEvent* event) {
  if (interaction_.mouseMove(*event, size())) update();
}

void ExoGlWindow::mouseReleaseEvent(QMouseEvent* event) {
  if (interaction_.mouseRelease(*event)) update();
}

void ExoGlWindow::wheelEvent(QWheelEvent* event) {
  if (interaction_.wheel(*event)) {
    interaction_.repick(size());
    update();
  }
  event->accept();
}

void ExoGlWindow::keyPressEvent(QKeyEvent* event) {
  if (interaction_.keyPress(*event, size())) {
    update();
    event->accept();
    return;
  }
  QOpenGLWindow::keyPressEvent(event);
}

}  // namespace seedumi
