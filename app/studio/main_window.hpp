#pragma once
// The studio's main window. It only composes: one dock per view, a display
// timer that polls the hub and refreshes the views, and the saved layout.
// Features live in widgets/ and in their own files here.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <QByteArray>
#include <QMainWindow>
#include <QStringList>

#include "app/studio/exo_adapter.hpp"
#include "app/studio/live_adapters.hpp"
#include "core/stream/stream_hub.hpp"
#include "widgets/health_panel.hpp"

class QDockWidget;
class QLabel;
class QMenu;
class QAction;
class QDialog;
class QTimer;

namespace seedumi {
class EpisodeBrowser;
class EpisodeCatalogBackend;
class ExoPanel;
class FisheyeView;
class HealthPanel;
class ReviewCatalog;
class MappingPanel;
class CalibrationBackend;
class ExportBackend;
class EvalBackend;
class EvalPanel;
class MappingRegistry;
class ReviewPanel;
class SessionBackend;
class SessionPanel;
class TraceView;
}  // namespace seedumi

namespace seedumi::studio {

// Restore: load the layout saved by the last run and save it on close.
// Default: the built-in layout, settings untouched (screenshots, tests, --reset-layout).
enum class LayoutPersistence : std::uint8_t { Restore = 0, Default };

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  static constexpr int kDisplayIntervalMs = 33;  // ~30 Hz

  // episodes: the catalog the Episodes dock browses; nullptr: no such dock.
  MainWindow(StreamHub& hub, SessionBackend& session, LayoutPersistence layout,
             EpisodeCatalogBackend* episodes = nullptr, QWidget* parent = nullptr);
  ~MainWindow() override;

  TraceView* traceView() const { return traces_; }
  FisheyeView* fisheyeView() const { return fisheye_; }
  ExoPanel* exoPanel() const { return exo_; }  // nullptr when the hand model failed to load
  QDockWidget* exoDock() const { return exo_dock_; }
  HealthPanel* healthPanel() const { return health_; }
  SessionPanel* sessionPanel() const { return session_panel_; }
  EpisodeBrowser* episodeBrowser() const { return browser_; }  // nullptr without a catalog
  void setStatusLine(const QString& text);
  // The status line's text, asked again after each setup the Session panel applies (the rig
  // it names may have been rebuilt) and on refreshStatusLine().
  void setStatusLineSource(std::function<QString()> source);
  void refreshStatusLine();
  QString statusLineText() const;
  // The catalog the Review dock opens episodes from (not owned; nullptr: none).
  void setReviewCatalog(ReviewCatalog* catalog);
  ReviewPanel* reviewPanel() const { return review_; }
  // The Mapping dock (a tab beside Session) and Tools > Calibrate…, after setReviewCatalog so
  // the panel compares human episodes with their replays. Both must outlive the window;
  // calibration may be nullptr (no wizard).
  void addMappingDock(MappingRegistry& registry, const std::string& rig,
                      CalibrationBackend* calibration);
  MappingPanel* mappingPanel() const { return mapping_; }  // nullptr before addMappingDock
  // File > Export…: a dataset from the browser's selected episodes (or every episode). The
  // backend must outlive the window; nullptr disables the action.
  void setExportBackend(ExportBackend* backend);
  // The Evaluation dock (campaigns, paper Table 1), tabbed with the traces; the backend must
  // outlive the window. Once.
  void addEvalDock(EvalBackend& backend);
  EvalPanel* evalPanel() const { return eval_; }  // nullptr before addEvalDock
  // Opens the Export dialog over the browser's selection; nullptr without a backend.
  QDialog* openExportDialog();
  // Raises the Review dock and opens the episode (the browser's openRequested lands here).
  void openEpisodeForReview(const QString& uid);
  // File > Open episode…: pick one from the catalog.
  void chooseEpisodeForReview();

  // The teleoperation figures the Health panel shows (nullopt: not teleoperating); polled on
  // each display tick.
  void setTeleopHealthSource(std::function<std::optional<TeleopHealth>()> source) {
    teleop_health_ = std::move(source);
  }
  // The task scene's objects for the 3D hands (live only; the review shows none), polled on
  // each display tick.
  void setScenePropsSource(HubHandPoseSource::PropsSource source) {
    hand_poses_.setProps(std::move(source));
  }
  // One display tick: poll health, pull new samples, show the latest frame.
  void refreshViews();
  void resetLayout();
  // Shows and raises the dock whose title or object name is `name` (its tab
  // comes to the front); false when no dock is called that.
  bool raiseDock(const QString& name);
  // Takes that dock out of its tab group and shows it beside the tab it shared (the fisheye and
  // the 3D hands at once, e.g. to compare the task scene in both); false when no dock is called
  // that.
  bool splitDock(const QString& name);
  // Every dock as "Title (object_name)", for the error about an unknown name.
  QStringList dockNames() const;
  // Grabs the window as it is now; IoError naming the file when it cannot be written.
  void writeScreenshot(const std::filesystem::path& file);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  // Panels with long rows of controls scroll instead of forcing the window wider than a
  // 1280-pixel screen; views that paint to fit their dock do not.
  enum class DockFit : std::uint8_t { PaintsToFit = 1, Scrolls };
  QDockWidget* addDock(const QString& title, const QString& object_name, QWidget* content,
                       Qt::DockWidgetArea area, DockFit fit);
  void buildMenus();
  void showShortcuts();

  StreamHub& hub_;
  LayoutPersistence layout_;
  HubTraceSource trace_source_;
  HubHandPoseSource hand_poses_;
  HealthMonitor monitor_;
  FisheyeFeed fisheye_feed_;
  TraceView* traces_ = nullptr;
  FisheyeView* fisheye_ = nullptr;
  ExoPanel* exo_ = nullptr;
  QDockWidget* exo_dock_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QAction* export_action_ = nullptr;
  ExportBackend* export_backend_ = nullptr;
  EvalPanel* eval_ = nullptr;  // View: one toggle per dock, then Reset layout
  HealthPanel* health_ = nullptr;
  SessionPanel* session_panel_ = nullptr;
  EpisodeBrowser* browser_ = nullptr;
  ReviewPanel* review_ = nullptr;
  ReviewCatalog* review_catalog_ = nullptr;
  MappingPanel* mapping_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* display_timer_ = nullptr;
  QByteArray default_state_;
  std::function<std::optional<TeleopHealth>()> teleop_health_;
  std::function<QString()> status_source_;
};

}  // namespace seedumi::studio
