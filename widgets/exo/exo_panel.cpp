#include "widgets/exo/exo_panel.hpp"

#include <QGuiApplication>
#include <QLabel>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QPixmap>
#include <QVBoxLayout>

#include "widgets/exo/exo_gl_window.hpp"
#include "widgets/exo/exo_sketch_view.hpp"

namespace seedumi {

OpenGlProbe probe_opengl() {
  OpenGlProbe probe;
  QOffscreenSurface surface;
  surface.create();
  if (!surface.isValid()) {
    probe.detail = QStringLiteral("no offscreen surface on platform '%1'")
                       .arg(QGuiApplication::platformName());
    return probe;
  }
  QOpenGLContext context;
  if (!context.create()) {
    probe.detail =
        QStringLiteral("no OpenGL context on platform '%1'").arg(QGuiApplication::platformName());
    return probe;
  }
  if (!context.makeCurrent(&surface)) {
    probe.detail = QStringLiteral("OpenGL context cannot be made current");
    return probe;
  }
  const auto* renderer = context.functions()->glGetString(GL_RENDERER);
  probe.detail = renderer ? QString::fromLatin1(reinterpret_cast<const char*>(renderer))
                          : QStringLiteral("unknown renderer");
  probe.usable = true;
  context.doneCurrent();
  return probe;
}

const QString& ExoPanel::softwareNote() {
  static const QString note = QStringLiteral("OpenGL unavailable: simplified view");
  return note;
}

ExoPanel::ExoPanel(std::shared_ptr<const ExoModels> models, HandPoseSource* source,
                   ExoRenderRequest request, QWidget* parent)
    : QWidget(parent), source_(source), scene_(std::move(models)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  OpenGlProbe probe;
  if (request == ExoRenderRequest::Auto) probe = probe_opengl();
  if (probe.usable) {
    path_ = ExoRenderPath::OpenGL;
    gl_window_ = new ExoGlWindow(scene_);
    gl_container_ = QWidget::createWindowContainer(gl_window_, this);  // owns the window
    gl_container_->setObjectName(QStringLiteral("exo_gl_container"));
    gl_container_->setMinimumSize(160, 160);
    gl_container_->setToolTip(tr("OpenGL: %1").arg(probe.detail));
    layout->addWidget(gl_container_, 1);
  } else {
    path_ = ExoRenderPath::Software;
    note_ = new QLabel(softwareNote(), this);
    note_->setObjectName(QStringLiteral("exo_software_note"));
    note_->setToolTip(probe.detail.isEmpty() ? tr("software view requested") : probe.detail);
    note_->setStyleSheet(QStringLiteral(
        "QLabel { background: #fff3cd; color: #664d03; border-bottom: 1px solid #e0c56e;"
        " padding: 4px 8px; font-weight: bold; }"));
    layout->addWidget(note_);
    sketch_view_ = new ExoSketchView(scene_, this);
    layout->addWidget(sketch_view_, 1);
  }
}

ExoPanel::~ExoPanel() = default;

void ExoPanel::refresh() {
  if (source_ == nullptr) return;
  scene_.setPoses(source_->poses());
  // Another task scene's objects: frame what is there now. Objects that only went away for a
  // while (the review shows none) and came back keep the operator's camera.
  const std::size_t shapes = scene_.props().shapes.size();
  if (shapes != 0 && shapes != framed_shapes_) {
    framed_shapes_ = shapes;
    resetCamera();
  }
  if (gl_window_) gl_window_->sceneChanged();
  if (sketch_view_) sketch_view_->sceneChanged();
}

QString ExoPanel::noteText() const {
  return note_ ? note_->text() : QString();
}

QWidget* ExoPanel::view() const {
  return gl_container_ ? gl_container_ : static_cast<QWidget*>(sketch_view_);
}

QObject* ExoPanel::inputTarget() const {
  return gl_window_ ? static_cast<QObject*>(gl_window_) : static_cast<QObject*>(sketch_view_);
}

QImage ExoPanel::grabView() const {
  return gl_window_ ? gl_window_->grabImage() : sketch_view_->grab().toImage();
}

void ExoPanel::paintViewOnto(QPixmap& shot, const QWidget& grabbed) const {
  // A dock behind a tab still says isVisible(); its visible region is empty.
  if (gl_window_ == nullptr || !gl_container_->isVisible() ||
      gl_container_->visibleRegion().isEmpty()) {
    return;
  }
  if (&grabbed != gl_container_ && !grabbed.isAncestorOf(gl_container_)) return;
  const QImage image = gl_window_->grabImage();
  if (image.isNull()) return;
  QPainter painter(&shot);
  painter.drawImage(QRect(gl_container_->mapTo(&grabbed, QPoint(0, 0)), gl_container_->size()),
                    image);
}

ExoInteraction& ExoPanel::interaction() {
  return gl_window_ ? gl_window_->interaction() : sketch_view_->interaction();
}

void ExoPanel::resetCamera() {
  interaction().resetCamera(view()->size());
  if (gl_window_) gl_window_->update();
  if (sketch_view_) sketch_view_->update();
}

QString ExoPanel::hoverText() const {
  return gl_window_ ? gl_window_->interaction().hoverText()
                    : sketch_view_->interaction().hoverText();
}

QWidget* make_exo_error_panel(const QString& reason, QWidget* parent) {
  auto* label = new QLabel(QObject::tr("3D hands unavailable: %1").arg(reason), parent);
  label->setObjectName(QStringLiteral("exo_model_error"));
  label->setWordWrap(true);
  label->setAlignment(Qt::AlignCenter);
  label->setStyleSheet(QStringLiteral("QLabel { color: #842029; padding: 12px; }"));
  return label;
}

}  // namespace seedumi
