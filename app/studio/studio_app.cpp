#include "app/studio/studio_app.hpp"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <QApplication>
#include <QMessageBox>
#include <QTimer>
#include <QWindow>

#include "app/studio/catalog_episode_backend.hpp"
#include "app/studio/catalog_mapping_registry.hpp"
#include "app/studio/demo_session.hpp"
#include "app/studio/live_adapters.hpp"
#include "app/studio/main_window.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/replay_launcher.hpp"
#include "app/studio/studio_calibration_backend.hpp"
#include "app/studio/studio_eval_backend.hpp"
#include "app/studio/studio_export_backend.hpp"
#include "app/studio/studio_options.hpp"
#include "app/studio/studio_rig.hpp"
#include "app/studio/task_scene_props.hpp"
#include "core/errors.hpp"
#include "core/review/review_catalog.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/session_panel.hpp"

namespace seedumi::studio {
namespace {

void report_error(DisplayMode mode, const std::string& text) {
  std::cerr << "seedumi-studio: error: " << text << std::endl;
  if (mode == DisplayMode::Screen && QApplication::instance() != nullptr &&
      QGuiApplication::platformName() != QLatin1String("offscreen")) {
    QMessageBox::critical(nullptr, QObject::tr("SEED-UMI Studio"), QString::fromStdString(text));
  }
}

void write_shot(MainWindow& window, const std::filesystem::path& file,
                std::vector<std::filesystem::path>& written) {
  try {
    window.writeScreenshot(file);
    written.push_back(file);
  } catch (const Error& e) {
    std::cerr << "seedumi-studio: error: " << e.what() << std::endl;
  }
}

void print_summary(RecorderSession& session, const std::vector<std::filesystem::path>& shots) {
  std::cout << "data root: " << session.root().path().string() << "\n"
            << "session: " << session.session_uid() << "\n";
  EpisodeFilter filter;
  filter.session_uid = session.session_uid();
  filter.discarded = DiscardedEpisodes::Include;
  for (const EpisodeRecord& e : session.catalog().list_episodes(filter)) {
    const std::string label = !e.success ? "unlabelled" : *e.success ? "success" : "failure";
    std::cout << "episode: " << e.uid << "  " << episode_status_name(e.status) << "  " << label
              << "  " << (session.root().path() / e.relative_path).string() << "\n";
  }
  for (const auto& shot : shots) std::cout << "screenshot: " << shot.string() << "\n";
  std::cout.flush();
}

// SEEDUMI_STUDIO_STARTUP_PROBE set: one stderr line with the start-up phases (ms
// since run_studio) once the window is exposed and the event loop runs; read by
// bench/bench_startup, which times exec -> that line from outside.
class StartupProbe {
 public:
  StartupProbe() : enabled_(qEnvironmentVariableIsSet("SEEDUMI_STUDIO_STARTUP_PROBE")) {}
  void mark(const char* phase) {
    if (enabled_)
      marks_ += std::string(marks_.empty() ? "" : ", ") + "\"" + phase +
                "_ms\": " + std::to_string(elapsed_ms());
  }
  void reportWhenExposed(QWidget& window) {
    if (!enabled_) return;
    auto* poll = new QTimer(&window);
    poll->setInterval(1);
    QObject::connect(poll, &QTimer::timeout, &window, [this, poll, &window] {
      if (window.windowHandle() == nullptr || !window.windowHandle()->isExposed()) return;
      poll->stop();
      poll->deleteLater();
      mark("exposed");
      std::cerr << "startup-probe: {" << marks_ << "}" << std::endl;
    });
    poll->start();
  }

 private:
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }
  bool enabled_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::string marks_;
};

}  // namespace

int run_studio(int argc, char** argv) {
  StartupProbe probe;
  StudioOptions options;
  try {
    options = parse_studio_options(std::vector<std::string>(argv, argv + argc));
  } catch (const ConfigError& e) {
    std::cerr << "seedumi-studio: error: " << e.what() << "\n\n" << studio_usage();
    return 2;
  }
  if (options.show_help) {
    std::cout << studio_usage();
    return 0;
  }
  const DisplayMode mode =
      detect_display_mode([](const char* name) -> const char* { return std::getenv(name); });
  if (mode == DisplayMode::Headless) {
    // Before QApplication: the platform plugin is chosen when it is constructed.
    qputenv("QT_QPA_PLATFORM", "offscreen");
    options.demo_session = true;
    std::cout << "no display: running offscreen with the demo session" << std::endl;
  }

  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("seedumi-studio"));
  QApplication::setOrganizationName(QStringLiteral("seedumi"));
  probe.mark("qapplication");

  StudioRig rig(options.rig);
  probe.mark("rig_open");
  std::unique_ptr<RecorderSession> session;
  try {
    session = std::make_unique<RecorderSession>(options.data_dir, rig.hub(), rig.name());
  } catch (const Error& e) {
    report_error(mode, e.what());
    return 1;
  }
  probe.mark("catalog_open");
  for (const RecoveryOutcome& r : session->recovered_at_start()) {
    std::cerr << "recovered episode " << r.uid << " -> " << r.folder.string()
              << (r.error.empty() ? "" : " (error: " + r.error + ")") << std::endl;
  }
  if (mode == DisplayMode::Headless && !options.screenshot_dir && !options.screenshot_file) {
    options.screenshot_dir = session->root().path() / "screenshots";
  }

  const bool scripted = options.demo_session || options.screenshot_file || options.quit_after_s;
  const LayoutPersistence layout =
      options.reset_layout || scripted ? LayoutPersistence::Default : LayoutPersistence::Restore;
  // The browser shares the session's catalog: both live on this (GUI) thread.
  CatalogEpisodeBackend episodes(session->catalog());
  CatalogReview review_catalog(session->catalog(), session->root().path());  // outlives the window
  // Fitted mappings of this data root, from the catalog (the same table `seedumi mapping` and
  // `seedumi calibrate --activate` use); outlives the window.
  CatalogMappingRegistry mappings(session->catalog(), session->root().path());
  // The wizard's calibration pipeline, on the sim rig (the only robot it calibrates for now);
  // outlives the window, its destructor stops a stage in progress.
  StudioCalibrationBackend calibration(session->root(), session->catalog(), "sim");
  // Paired replay on the offline sim robot (the only robot it drives for now). Built before the
  // window so it outlives it: its destructor cancels a batch in progress and waits for the tick.
  StudioReplayLauncher replay_launcher(session->root(), session->catalog(), "sim", std::nullopt);
  // File > Export…: datasets from this data root (outlives the window; its destructor stops an
  // export in progress).
  StudioExportBackend exporter(session->root(), session->catalog());
  // The Evaluation dock's campaigns on the offline sim robot, or operator-paced on the studio's
  // rig (outlives the window; its destructor ends the rollout in progress safely).
  StudioEvalBackend evaluator(session->root(), session->catalog(), &rig);
  session->attach_rig(&rig);
  StudioSceneProps scene_props(rig);  // outlives the window, which polls it
  MainWindow window(rig.hub(), *session, layout, &episodes);
  window.setScenePropsSource([&scene_props] { return scene_props.poll(); });
  window.setTeleopHealthSource([&rig] { return teleop_health(rig); });
  window.setExportBackend(&exporter);
  if (window.episodeBrowser() != nullptr)
    window.episodeBrowser()->setReplayLauncher(&replay_launcher);
  window.setReviewCatalog(&review_catalog);
  window.addMappingDock(mappings, rig.name(), &calibration);
  window.addEvalDock(evaluator);
  window.sessionPanel()->setCountdownSeconds(options.countdown_s);
  window.sessionPanel()->setOperatorName(QString::fromStdString(options.operator_name));
  window.sessionPanel()->reloadSetupChoices();
  // Re-read whenever the Session panel rebuilds the rig (a sim task is its own rig file).
  window.setStatusLineSource([&rig, &session] {
    return QObject::tr("Rig: %1   \u00B7   Data: %2   \u00B7   Session: %3")
        .arg(QString::fromStdString(rig.name()),
             QString::fromStdString(session->root().path().string()),
             QString::fromStdString(session->session_uid()));
  });
  window.fisheyeView()->setLens(rig.fisheye_lens());
  QObject::connect(window.sessionPanel(), &SessionPanel::setupApplied, &window,
                   [&window, &rig] { window.fisheyeView()->setLens(rig.fisheye_lens()); });
  for (const std::string& dock : options.split_docks) {
    if (!window.splitDock(QString::fromStdString(dock))) {
      report_error(mode, "--split-dock: no dock called '" + dock + "'; the docks are: " +
                             window.dockNames().join(QStringLiteral(", ")).toStdString());
      return 2;
    }
  }
  for (const std::string& dock : options.show_docks) {
    if (!window.raiseDock(QString::fromStdString(dock))) {
      report_error(mode, "--show-dock: no dock called '" + dock + "'; the docks are: " +
                             window.dockNames().join(QStringLiteral(", ")).toStdString());
      return 2;
    }
  }
  probe.mark("window_built");
  rig.start();
  probe.mark("rig_started");
  try {
    if (const std::optional<SessionSetup> setup = session_setup_from_options(options, *session)) {
      session->apply_setup(*setup);
      window.sessionPanel()->reloadSetupChoices();
      window.fisheyeView()->setLens(rig.fisheye_lens());
      window.refreshStatusLine();  // the rig was rebuilt: a task scene has its own name
    }
  } catch (const std::exception& e) {
    report_error(mode, e.what());
    return 2;
  }
  window.show();
  probe.reportWhenExposed(window);

  std::vector<std::filesystem::path> shots;
  if (options.screenshot_file) {
    const auto file = *options.screenshot_file;
    QTimer::singleShot(static_cast<int>(options.effective_screenshot_delay_s() * 1000.0),
                       Qt::PreciseTimer, &window,
                       [&window, file, &shots] { write_shot(window, file, shots); });
  }
  if (options.quit_after_s) {
    QTimer::singleShot(static_cast<int>(*options.quit_after_s * 1000.0), Qt::PreciseTimer, &app,
                       &QApplication::quit);
  }
  std::unique_ptr<DemoSession> demo;
  if (options.demo_session) {
    demo = std::make_unique<DemoSession>(*window.sessionPanel(), *window.traceView());
    QObject::connect(demo.get(), &DemoSession::milestone, &window, [&](const QString& name) {
      if (options.screenshot_dir) {
        write_shot(window, *options.screenshot_dir / ("studio-" + name.toStdString() + ".png"),
                   shots);
      }
    });
    if (!options.quit_after_s) {
      QObject::connect(demo.get(), &DemoSession::finished, &app, &QApplication::quit);
    }
    demo->start();
  }

  const int rc = QApplication::exec();
  if (session->recording()) {
    try {
      session->stop_episode();
    } catch (const Error& e) {
      std::cerr << "seedumi-studio: error: stopping the episode in progress: " << e.what() << "\n";
    }
  }
  rig.stop();
  if (scripted) print_summary(*session, shots);
  return rc;
}

}  // namespace seedumi::studio
