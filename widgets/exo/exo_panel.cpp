#include "widgets/exo/exo_panel.hpp"

#include <QGuiApplication>
#include <QLabel>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QVBoxLayout>

#include "widgets/exo/exo_gl_view.hpp"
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
    gl_view_ = new ExoGlView(scene_, this);
    gl_view_->setToolTip(tr("OpenGL: %1").arg(probe.detail));
    layout->addWidget(gl_view_, 1);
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
  if (gl_view_) gl_view_->sceneChanged();
  if (sketch_view_) sketch_view_->sceneChanged();
}

QString ExoPanel::noteText() const {
  return note_ ? note_->text() : QString();
}

QWidget* ExoPanel::view() const {
  return gl_view_ ? static_cast<QWidget*>(gl_view_) : static_cast<QWidget*>(sketch_view_);
}

ExoInteraction& ExoPanel::interaction() {
  return gl_view_ ? gl_view_->interaction() : sketch_view_->interaction();
}

QString ExoPanel::hoverText() const {
  return gl_view_ ? gl_view_->interaction().hoverText() : sketch_view_->interaction().hoverText();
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
