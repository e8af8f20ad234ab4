// The Episodes dock in the studio's main window over a real recording
// session: tabified with Health (Health raised), listing the catalog, and
// following the session panel's episodes without waiting for its poll.
// With SEEDUMI_BROWSER_SCREENSHOT=FILE it also writes the window with the
// dock raised (docs/screenshots/studio-browser.png comes from here).
#include <filesystem>

#include <QDockWidget>
#include <QSettings>
#include <QSignalSpy>
#include <QTabBar>
#include <QTemporaryDir>
#include <QtTest>

#include "app/studio/catalog_episode_backend.hpp"
#include "app/studio/main_window.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/time/clock.hpp"
#include "tests/widgets/browser/browser_test_catalog.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/browser/episode_table_model.hpp"
#include "widgets/browser/episode_table_view.hpp"
#include "widgets/session_panel.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

constexpr TimeNs kMinuteNs = 60'000'000'000;

bool wait_for_rows(const StreamHub& hub, std::uint64_t rows) {
  const std::uint64_t target = hub.received(StreamKind::HumanEncoders) + rows;
  return QTest::qWaitFor([&] { return hub.received(StreamKind::HumanEncoders) >= target; }, 60000);
}

// The current tab of the dock tab bar that holds a tab titled `member`.
QString raised_tab(const QMainWindow& window, const QString& member) {
  for (const QTabBar* bar : window.findChildren<QTabBar*>()) {
    for (int i = 0; i < bar->count(); ++i) {
      if (bar->tabText(i) == member) return bar->tabText(bar->currentIndex());
    }
  }
  return QStringLiteral("<no tab bar with %1>").arg(member);
}

// What a morning at a collection station leaves in the catalog.
void populate(const std::filesystem::path& root) {
  Catalog c(root / "catalog.sqlite");
  const TimeNs t0 = realtime_now_ns() - 90 * kMinuteNs;
  using test::add_episode;
  add_episode(c, {"ep-screw-01", EpisodeKind::HumanDemo, "screw_driving", "rigid_block", "alice",
                  t0, 12.4, EpisodeStatus::Complete, true, "clean run"});
  add_episode(c, {"ep-screw-02", EpisodeKind::HumanDemo, "screw_driving", "rigid_block", "alice",
                  t0 + 2 * kMinuteNs, 9.8, EpisodeStatus::Complete, false,
                  "thumb slipped off the screw head"});
  add_episode(c, {"ep-airpods-01", EpisodeKind::HumanDemo, "airpods_insertion", "", "bob",
                  t0 + 10 * kMinuteNs, 7.1, EpisodeStatus::Recovered, std::nullopt, ""});
  add_episode(c, {"ep-babble-01", EpisodeKind::Babbling, "", "", "bob", t0 + 20 * kMinuteNs, 60.0,
                  EpisodeStatus::Complete, std::nullopt, "protocol A, 0.5 Hz"});
  add_episode(
      c, {"ep-ball-01", EpisodeKind::HumanDemo, "ball_throwing", "rubber_ball", "carol",
          t0 + 30 * kMinuteNs, 4.0, EpisodeStatus::Discarded, std::nullopt, "dropped the ball"});
  add_episode(c, {"rp-screw-01", EpisodeKind::RobotReplay, "screw_driving", "rigid_block", "",
                  t0 + 40 * kMinuteNs, 12.4, EpisodeStatus::Complete, std::nullopt, ""});
  c.link_replay("ep-screw-01", "rp-screw-01", "map-f0-poly-01");
  c.set_trim("ep-screw-01", 800'000'000, 11'600'000'000);
}

}  // namespace

class TstBrowserStudio : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(settings_dir_.isValid());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir_.path());
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir_.path());
  }

  void episodesDockFollowsTheCatalogAndTheSession() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    const std::filesystem::path root(data.path().toStdString());
    populate(root);
    StudioRig rig("sim");
    RecorderSession session(root, rig.hub(), rig.name());
    CatalogEpisodeBackend backend(session.catalog());
    MainWindow window(rig.hub(), session, LayoutPersistence::Default, &backend);
    window.sessionPanel()->setCountdownSeconds(0);
    window.sessionPanel()->setOperatorName(QStringLiteral("dana"));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));

    EpisodeBrowser* browser = window.episodeBrowser();
    QVERIFY(browser != nullptr);
    browser->setRefreshIntervalMs(0);  // what follows must come from the session's signals
    auto* episodes = window.findChild<QDockWidget*>(QStringLiteral("dock_episodes"));
    auto* health = window.findChild<QDockWidget*>(QStringLiteral("dock_health"));
    QVERIFY(episodes != nullptr && health != nullptr);
    QVERIFY(window.tabifiedDockWidgets(health).contains(episodes));
    QCOMPARE(raised_tab(window, QStringLiteral("Episodes")), QStringLiteral("Health"));
    QCOMPARE(browser->shownUids().size(), std::size_t(5));  // the bin hidden
    const EpisodeTableModel& m = *browser->model();
    QCOMPARE(m.index(*m.rowOf("rp-screw-01"), EpisodeTableModel::kLink).data().toString(),
             QStringLiteral("\u2190 ep-screw-01"));

    rig.start();
    QVERIFY(wait_for_rows(rig.hub(), 100));
    QSignalSpy started(window.sessionPanel(), &SessionPanel::episodeStarted);
    window.sessionPanel()->requestStart();
    QCOMPARE(started.count(), 1);
    const std::string uid = started.at(0).at(0).toString().toStdString();
    QVERIFY(!uid.empty());
    QVERIFY(m.rowOf(uid).has_value());
    QCOMPARE(m.index(*m.rowOf(uid), EpisodeTableModel::kStatus).data().toString(),
             QStringLiteral("recording"));
    QVERIFY(wait_for_rows(rig.hub(), 400));
    window.sessionPanel()->requestStop();
    window.sessionPanel()->labelLast(true);
    QCOMPARE(m.index(*m.rowOf(uid), EpisodeTableModel::kStatus).data().toString(),
             QStringLiteral("complete"));
    QCOMPARE(m.index(*m.rowOf(uid), EpisodeTableModel::kLabel).data().toString(),
             QStringLiteral("success"));
    QCOMPARE(m.index(*m.rowOf(uid), EpisodeTableModel::kOperator).data().toString(),
             QStringLiteral("dana"));

    episodes->raise();
    QTRY_COMPARE(raised_tab(window, QStringLiteral("Episodes")), QStringLiteral("Episodes"));
    browser->selectUids({"ep-screw-01", "ep-airpods-01"});
    browser->table()->setFocus();
    QVERIFY(browser->action(BrowserAction::Replay)->isEnabled());
    const QByteArray shot = qgetenv("SEEDUMI_BROWSER_SCREENSHOT");
    if (!shot.isEmpty()) {
      // As a researcher lays it out (View menu): the live traces closed, the table gets their room.
      for (const char* name : {"dock_traces", "dock_review"}) {
        window.findChild<QDockWidget*>(QLatin1String(name))->hide();
      }
      QTest::qWait(1500);  // a second of live traces and a fisheye frame behind the table
      window.writeScreenshot(std::filesystem::path(shot.toStdString()));
    }
    rig.stop();
  }

 private:
  QTemporaryDir settings_dir_;
};

QTEST_MAIN(TstBrowserStudio)
#include "tst_browser_studio.moc"
