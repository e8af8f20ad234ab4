#pragma once
// The "3D hands" panel: the human pose and the robot pose as two overlaid
// hands with the exoskeleton layer. It decides once, at construction, whether
// OpenGL is usable here; where it is not (the offscreen platform, a broken
// driver) it shows the software sketch under a visible note instead of
// creating a GL widget, which would crash Qt 6.4 on such platforms.
#include <cstdint>
#include <filesystem>
#include <memory>

#include <QString>
#include <QWidget>

#include "widgets/exo/exo_scene.hpp"
#include "widgets/exo/hand_pose_source.hpp"

class QLabel;

namespace seedumi {

class ExoGlView;
class ExoInteraction;
class ExoSketchView;

enum class ExoRenderPath : std::uint8_t { OpenGL, Software };
enum class ExoRenderRequest : std::uint8_t { Auto, Software };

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
  QWidget* view() const;
  ExoInteraction& interaction();
  const ExoScene& scene() const { return scene_; }
  QString hoverText() const;

 private:
  HandPoseSource* source_;
  ExoScene scene_;
  ExoRenderPath path_ = ExoRenderPath::Software;
  ExoGlView* gl_view_ = nullptr;
  ExoSketchView* sketch_view_ = nullptr;
  QLabel* note_ = nullptr;
};

// Where the model cannot be loaded: the reason, in the dock, instead of a view.
QWidget* make_exo_error_panel(const QString& reason, QWidget* parent = nullptr);

}  // namespace seedumi
