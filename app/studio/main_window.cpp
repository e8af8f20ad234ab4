#include "app/studio/main_window.hpp"

#include <algorithm>

#include "widgets/eval/eval_panel.hpp"
#include "widgets/export/export_dialog.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPixmap>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>

#include "app/studio/exo_adapter.hpp"
#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/exo/exo_panel.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/health_panel.hpp"
#include "widgets/mapping/mapping_panel.hpp"
#include "widgets/review/review_panel.hpp"
#include "widgets/session_panel.hpp"
#include "widgets/trace_view.hpp"
#include "widgets/trace_view_toolbar.hpp"

namespace seedumi::studio {
namespace {

constexpr const char* kSettingsOrganisation = "seedumi";
constexpr const char* kSettingsApplication = "studio";
// Bump when docks are added or renamed, so an old saved layout is not forced on a new window.
constexpr int kLayoutVersion = 5;

}  // namespace

MainWindow::MainWindow(StreamHub& hub, SessionBackend& session, LayoutPersistence layout,
                       EpisodeCatalogBackend* episodes, QWidget* parent)
    : QMainWindow(parent), hub_(hub), layout_(layout), trace_source_(hub), hand_poses_(hub) {
  setWindowTitle(tr("SEED-UMI Studio"));
  setDockNestingEnabled(true);
  setDockOptions(AnimatedDocks | AllowNestedDocks | AllowTabbedDocks);
  // Docks only: the central widget is an empty placeholder QMainWindow requires.
  auto* placeholder = new QWidget(this);
  placeholder->hide();
  setCentralWidget(placeholder);

  traces_ = new TraceView(hand_trace_channels(), 4, this);
  traces_->setSource(&trace_source_);
  fisheye_ = new FisheyeView(this);
  health_ = new HealthPanel(this);
  session_panel_ = new SessionPanel(session, this);

  // The trace toolbar's finger buttons are the grid's rows: one finger each.
  QStringList fingers;
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const std::string_view name = HandLayout::finger_name(static_cast<Finger>(f));
    fingers << QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size()));
  }
  auto* trace_panel = new QWidget(this);
  auto* trace_layout = new QVBoxLayout(trace_panel);
  trace_layout->setContentsMargins(0, 0, 0, 0);
  trace_layout->setSpacing(0);
  trace_layout->addWidget(new TraceViewToolbar(*traces_, fingers, trace_panel));
  trace_layout->addWidget(traces_, 1);
  QDockWidget* traces = addDock(tr("Live traces"), "dock_traces", trace_panel,
                                Qt::LeftDockWidgetArea, DockFit::PaintsToFit);
  QDockWidget* health =
      addDock(tr("Health"), "dock_health", health_, Qt::LeftDockWidgetArea, DockFit::Scrolls);
  QDockWidget* session_dock = addDock(tr("Session"), "dock_session", session_panel_,
                                      Qt::RightDockWidgetArea, DockFit::PaintsToFit);
  QDockWidget* fisheye = addDock(tr("Fisheye"), "dock_fisheye", fisheye_, Qt::RightDockWidgetArea,
                                 DockFit::PaintsToFit);
  splitDockWidget(traces, health, Qt::Vertical);
  splitDockWidget(session_dock, fisheye, Qt::Vertical);
  // The 3D hands share the fisheye's place, one tab away; a model that fails
  // to load shows its reason in the dock rather than stopping the studio.
  QWidget* exo_content = nullptr;
  try {
    exo_ =
        new ExoPanel(ExoModels::load(hand_model_dir()), &hand_poses_, ExoRenderRequest::Auto, this);
    exo_content = exo_;
  } catch (const Error& e) {
    exo_content = make_exo_error_panel(QString::fromStdString(e.what()), this);
  }
  exo_dock_ = addDock(tr("3D hands"), "dock_exo", exo_content, Qt::RightDockWidgetArea,
                      DockFit::PaintsToFit);
  tabifyDockWidget(fisheye, exo_dock_);
  fisheye->raise();
  // Review shares the traces' place: live traces first, the review one tab away.
  review_ = new ReviewPanel(nullptr, this);
  QDockWidget* review =
      addDock(tr("Review"), "dock_review", review_, Qt::LeftDockWidgetArea, DockFit::Scrolls);
  // While the Review tab is on screen the 3D hands show the reviewed episode at the playhead
  // (human encoders and the robot side: its replay's encoders, else its own joint state).
  hand_poses_.setReviewPoses([this](HandPoses& out) {
    if (review_ == nullptr || review_->episodeUid().isEmpty() || review_->visibleRegion().isEmpty())
      return false;
    const std::int64_t t = review_->playheadNs();
    out.human_rad = review_->jointsAt(ReviewTrack::HumanEncoders, t);
    out.robot_rad = review_->replay() != nullptr
                        ? review_->jointsAt(ReviewTrack::RobotEncoders, t)
                        : review_->jointsAt(ReviewTrack::RobotJointState, t);
    return true;
  });
  tabifyDockWidget(traces, review);
  traces->raise();
  if (episodes != nullptr) {
    browser_ = new EpisodeBrowser(*episodes, this);
    QDockWidget* episodes_dock = addDock(tr("Episodes"), "dock_episodes", browser_,
                                         Qt::LeftDockWidgetArea, DockFit::Scrolls);
    tabifyDockWidget(health, episodes_dock);
    // The operator watches health while recording. raise() picks the tab only
    // once the tab bar exists, which the layout makes on its first activation.
    QMainWindow::layout()->activate();
    health->raise();
    // The session panel's episodes show up without waiting for the next poll.
    connect(session_panel_, &SessionPanel::episodeStarted, browser_, &EpisodeBrowser::refresh);
    connect(session_panel_, &SessionPanel::episodeStopped, browser_, &EpisodeBrowser::refresh);
    connect(session_panel_, &SessionPanel::episodeLabelled, browser_, &EpisodeBrowser::refresh);
    connect(session_panel_, &SessionPanel::episodeDiscarded, browser_, &EpisodeBrowser::refresh);
  }
  if (browser_ != nullptr) {
    connect(browser_, &EpisodeBrowser::openRequested, this, &MainWindow::openEpisodeForReview);
  }
  resize(1280, 800);
  resizeDocks({traces, session_dock}, {820, 440}, Qt::Horizontal);
  resizeDocks({traces, health}, {520, 230}, Qt::Vertical);
  resizeDocks({session_dock, fisheye}, {390, 360}, Qt::Vertical);
  default_state_ = saveState(kLayoutVersion);
  buildMenus();

  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("statusLine"));
  statusBar()->addWidget(status_, 1);
  connect(session_panel_, &SessionPanel::setupApplied, this, &MainWindow::refreshStatusLine);

  if (layout_ == LayoutPersistence::Restore) {
    QSettings settings(kSettingsOrganisation, kSettingsApplication);
    restoreGeometry(settings.value("main_window/geometry").toByteArray());
    restoreState(settings.value("main_window/state").toByteArray(), kLayoutVersion);
    traces_->setArrangement(arrangementFromName(settings.value("traces/arrangement").toString()));
    showAllBut(*traces_, settings.value("traces/hidden_joints").toStringList());
  }

  display_timer_ = new QTimer(this);
  display_timer_->setInterval(kDisplayIntervalMs);
  connect(display_timer_, &QTimer::timeout, this, &MainWindow::refreshViews);
  display_timer_->start();
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::addDock(const QString& title, const QString& object_name, QWidget* content,
                                 Qt::DockWidgetArea area, DockFit fit) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(object_name);  // saveState() keys the layout by object name
  if (fit == DockFit::Scrolls) {
    auto* scroll = new QScrollArea(dock);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setWidget(content);
    dock->setWidget(scroll);
  } else {
    dock->setWidget(content);
  }
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                    QDockWidget::DockWidgetClosable);
  addDockWidget(area, dock);
  return dock;
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open =
      file->addAction(tr("&Open episode\u2026"), this, &MainWindow::chooseEpisodeForReview);
  open->setShortcut(QKeySequence::Open);
  export_action_ =
      file->addAction(tr("&Export dataset\u2026"), this, [this] { openExportDialog(); });
  export_action_->setShortcut(QKeySequence(tr("Ctrl+E")));
  export_action_->setEnabled(false);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    view_menu_->addAction(dock->toggleViewAction());
  view_menu_->addSeparator();
  view_menu_->addAction(tr("&Reset layout"), this, &MainWindow::resetLayout);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Keyboard shortcuts"), this, &MainWindow::showShortcuts);
}

void MainWindow::showShortcuts() {
  QMessageBox::information(
      this, tr("Keyboard shortcuts"),
      tr("Space\tstart / stop an episode (a foot pedal that types Space works too)\n"
         "Del\tdiscard the last episode\n"
         "S\tlabel the last episode a success\n"
         "F\tlabel the last episode a failure\n"
         "Double-click a trace\tfocus that joint; Esc returns to all joints\n"
         "In the episode table (selected rows): Enter open, S / F / U label success / failure /\n"
         "\tnone, N note, Del discard, R restore, P replay on the robot; F5 refresh\n"
         "Review (while it has focus): Space play / pause, I / O in / out point, M marker,\n"
         "\t[ ] previous / next marker, Left / Right one frame, Ctrl+Z / Ctrl+Shift+Z undo / redo\n"
         "Ctrl+O\topen an episode for review\n"
         "Ctrl+Q\tquit"));
}

void MainWindow::addMappingDock(MappingRegistry& registry, const std::string& rig,
                                CalibrationBackend* calibration) {
  if (mapping_ != nullptr) return;
  // The default layout gets the dock first; a saved layout is applied over it again.
  restoreState(default_state_, kLayoutVersion);
  mapping_ = new MappingPanel(registry, rig, calibration, review_catalog_, this);
  QDockWidget* dock =
      addDock(tr("Mapping"), "dock_mapping", mapping_, Qt::RightDockWidgetArea, DockFit::Scrolls);
  if (auto* session_dock = findChild<QDockWidget*>("dock_session")) {
    tabifyDockWidget(session_dock, dock);
    QMainWindow::layout()->activate();
    session_dock->raise();  // the operator's panel stays in front
  }
  default_state_ = saveState(kLayoutVersion);
  if (layout_ == LayoutPersistence::Restore) {
    QSettings settings(kSettingsOrganisation, kSettingsApplication);
    restoreState(settings.value("main_window/state").toByteArray(), kLayoutVersion);
  }
  QAction* help = menuBar()->actions().isEmpty() ? nullptr : menuBar()->actions().last();
  auto* tools = new QMenu(tr("&Tools"), menuBar());
  tools->addAction(tr("&Calibrate\u2026"), mapping_, [this] { mapping_->openWizard(); });
  menuBar()->insertMenu(help, tools);
  // Before the separator and Reset layout, after the docks built with the window.
  const QList<QAction*> view_actions = view_menu_->actions();
  view_menu_->insertAction(view_actions.value(view_actions.size() - 2), dock->toggleViewAction());
}

void MainWindow::addEvalDock(EvalBackend& backend) {
  if (eval_ != nullptr) return;
  restoreState(default_state_, kLayoutVersion);
  eval_ = new EvalPanel(backend, this);
  QDockWidget* dock =
      addDock(tr("Evaluation"), "dock_eval", eval_, Qt::LeftDockWidgetArea, DockFit::Scrolls);
  // The matrix wants the traces' room; the live traces stay in front.
  if (auto* traces = findChild<QDockWidget*>("dock_traces")) {
    tabifyDockWidget(traces, dock);
    QMainWindow::layout()->activate();
    traces->raise();
  }
  default_state_ = saveState(kLayoutVersion);
  if (layout_ == LayoutPersistence::Restore) {
    QSettings settings(kSettingsOrganisation, kSettingsApplication);
    restoreState(settings.value("main_window/state").toByteArray(), kLayoutVersion);
  }
  const QList<QAction*> view_actions = view_menu_->actions();
  view_menu_->insertAction(view_actions.value(view_actions.size() - 2), dock->toggleViewAction());
}

void MainWindow::setExportBackend(ExportBackend* backend) {
  export_backend_ = backend;
  if (export_action_ != nullptr) export_action_->setEnabled(backend != nullptr);
}

QDialog* MainWindow::openExportDialog() {
  if (export_backend_ == nullptr) return nullptr;
  std::vector<std::string> uids;
  if (browser_ != nullptr) uids = browser_->selectedUids();
  auto* dialog = new ExportDialog(*export_backend_, std::move(uids), this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->show();
  return dialog;
}

void MainWindow::setReviewCatalog(ReviewCatalog* catalog) {
  review_catalog_ = catalog;
  review_->setCatalog(catalog);
}

void MainWindow::openEpisodeForReview(const QString& uid) {
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("dock_review"))) {
    dock->show();
    dock->raise();
  }
  review_->openEpisode(uid);
  review_->setFocus();
}

void MainWindow::chooseEpisodeForReview() {
  if (review_catalog_ == nullptr) return;
  std::vector<ReviewListing> listing;
  try {
    listing = review_catalog_->reviewable_episodes();
  } catch (const Error& e) {
    QMessageBox::warning(this, tr("Open episode"), QString::fromStdString(e.what()));
    return;
  }
  if (listing.empty()) {
    QMessageBox::information(this, tr("Open episode"),
                             tr("The catalog has no recorded episode yet."));
    return;
  }
  QStringList items;
  for (const ReviewListing& l : listing) items << QString::fromStdString(l.uid + "  " + l.label);
  bool ok = false;
  const QString choice = QInputDialog::getItem(this, tr("Open episode"), tr("Episode to review:"),
                                               items, 0, false, &ok);
  if (!ok) return;
  const auto index = items.indexOf(choice);
  if (index >= 0)
    openEpisodeForReview(QString::fromStdString(listing[static_cast<std::size_t>(index)].uid));
}

void MainWindow::setStatusLine(const QString& text) {
  status_->setText(text);
}

void MainWindow::setStatusLineSource(std::function<QString()> source) {
  status_source_ = std::move(source);
  refreshStatusLine();
}

void MainWindow::refreshStatusLine() {
  if (status_source_) status_->setText(status_source_());
}

QString MainWindow::statusLineText() const {
  return status_->text();
}

void MainWindow::resetLayout() {
  restoreState(default_state_, kLayoutVersion);
}

void MainWindow::refreshViews() {
  const HealthReport report = monitor_.poll(hub_);
  traces_->refresh();
  if (exo_ != nullptr) exo_->refresh();
  HealthSnapshot health = health_snapshot(report);
  if (teleop_health_) health.teleop = teleop_health_();
  health_->setHealth(health);
  FisheyeFeed::Update frame = fisheye_feed_.poll(hub_, report);
  if (frame.new_frame) {
    fisheye_->setFrame(frame.image, frame.stats);
  } else {
    fisheye_->setStats(frame.stats);
  }
}

bool MainWindow::raiseDock(const QString& name) {
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->windowTitle() != name && dock->objectName() != name) continue;
    dock->show();
    dock->raise();
    return true;
  }
  return false;
}

bool MainWindow::splitDock(const QString& name) {
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->windowTitle() != name && dock->objectName() != name) continue;
    dock->show();
    const QList<QDockWidget*> tabbed = tabifiedDockWidgets(dock);
    if (tabbed.isEmpty()) return true;  // already on its own
    QDockWidget* neighbour = tabbed.first();
    neighbour->show();
    splitDockWidget(neighbour, dock, Qt::Horizontal);
    // Half each, asking for 320 px apiece: the column grows at the expense of the traces as far
    // as their minimum width lets it (about 290 px each in the default 1280 px window).
    const int each = std::max(320, neighbour->width() / 2);
    resizeDocks({neighbour, dock}, {each, each}, Qt::Horizontal);
    return true;
  }
  return false;
}

QStringList MainWindow::dockNames() const {
  QStringList names;
  for (const QDockWidget* dock : findChildren<QDockWidget*>())
    names << QStringLiteral("%1 (%2)").arg(dock->windowTitle(), dock->objectName());
  return names;
}

void MainWindow::writeScreenshot(const std::filesystem::path& file) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  refreshViews();  // the picture shows the state of now, not of the last display tick
  QPixmap shot = grab();
  // The 3D view is a native GL window, blank in grab(): its picture is read back and painted in.
  if (exo_ != nullptr) exo_->paintViewOnto(shot, *this);
  if (shot.isNull() || !shot.save(QString::fromStdString(file.string()), "PNG")) {
    throw IoError("cannot write screenshot " + file.string());
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (layout_ == LayoutPersistence::Restore) {
    QSettings settings(kSettingsOrganisation, kSettingsApplication);
    settings.setValue("main_window/geometry", saveGeometry());
    settings.setValue("main_window/state", saveState(kLayoutVersion));
    settings.setValue("traces/arrangement", arrangementName(traces_->arrangement()));
    settings.setValue("traces/hidden_joints", hiddenChannelNames(*traces_));
  }
  QMainWindow::closeEvent(event);
}

}  // namespace seedumi::studio
