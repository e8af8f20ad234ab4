#pragma once
// The "3D hands" panel: the human pose and the robot pose as two overlaid
// hands with the exoskeleton layer. It decides once, at construction, whether
// OpenGL is usable here; where it is not (the offscreen platform, a broken
// driver) it shows the software sketch under a visible note instead of
// creating a GL window, which would crash Qt 6.4 on such platforms.
// The OpenGL view is a native window in a container: QWidget::grab() of an
// ancestor shows a blank there, so screenshots go through paintViewOnto().
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include <QString>
#include <QWidget>

#include "widgets/exo/exo_scene.hpp"
#include "widgets/exo/hand_pose_source.hpp"

class QLabel;
class QObject;
class QPixmap;

namespace seedumi {

class ExoGlWindow;
class ExoInteraction;
class ExoSketchView;

enum class ExoRenderPath : std::uint8_t { OpenGL = 0, Software };
enum class ExoRenderRequest : std::uint8_t { Auto = 0, Software };

struct OpenGlProbe {
  bool usable = false;
  QString detail;  // the renderer when usable, else why not
};
// Creates a context on an offscreen surface and makes it current; needs a QGuiApplication.
OpenGlProbe probe_opengl();

class ExoPanel : public QWidget {
  Q_OBJECT
 public:
  static const QString& softwareNote();  // "OpenGL unavailable: simplified view"

  // `source` may be null (nothing drawn until setSource) and must outlive the panel.
  ExoPanel(std::shared_ptr<const ExoModels> models, HandPoseSource* source,
           ExoRenderRequest request = ExoRenderRequest::Auto, QWidget* parent = nullptr);
  ~ExoPanel() override;

  void setSource(HandPoseSource* source) { source_ = source; }
  // One display tick: new poses from the source, repaint.
  void refresh();

  ExoRenderPath renderPath() const { return path_; }
  QString noteText() const;  // empty on the OpenGL path
  // The widget showing the hands (on the OpenGL path, the window container).
  QWidget* view() const;
  // Where mouse and key events for the view go: the GL window or the sketch widget.
  QObject* inputTarget() const;
  ExoGlWindow* glWindow() const { return gl_window_; }  // nullptr on the software path
  // The view's picture as the user sees it (the GL image read back explicitly).
  QImage grabView() const;
  // Paints grabView() over `shot`, a QWidget::grab() of `grabbed` (an ancestor),
  // where the view sits; nothing when the view is hidden (a tab behind) or software.
  void paintViewOnto(QPixmap& shot, const QWidget& grabbed) const;
  ExoInteraction& interaction();
  // The start-up camera (Home or double-click on the view does the same).
  void resetCamera();
  const ExoScene& scene() const { return scene_; }
  QString hoverText() const;

 private:
  HandPoseSource* source_;
  ExoScene scene_;
  ExoRenderPath path_ = ExoRenderPath::Software;
  ExoGlWindow* gl_window_ = nullptr;
  QWidget* gl_container_ = nullptr;
  ExoSketchView* sketch_view_ = nullptr;
  QLabel* note_ = nullptr;
  std::size_t framed_shapes_ = 0;  // task objects the camera was last framed for
};

// Where the model cannot be loaded: the reason, in the dock, instead of a view.
QWidget* make_exo_error_panel(const QString& reason, QWidget* parent = nullptr);

}  // namespace seedumi
