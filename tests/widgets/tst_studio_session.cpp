// Real sessions on the simulated rig in a temporary data root: the session
// panel drives the recording controller, and the catalog and the episode
// folders end up as the operator was told; a whole session clicked through
// the main window's real buttons. Also the main window: its views fill with
// live data (the fisheye undistorted with the rig's lens), its screenshot,
// and its saved layout (docks, trace arrangement, hidden joints).
#include <filesystem>

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>

#include "app/studio/main_window.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/storage/episode_store.hpp"
#include "tests/widgets/widget_test_util.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/health_panel.hpp"
#include "widgets/session_panel.hpp"
#include "widgets/trace_colors.hpp"
#include "widgets/trace_view.hpp"
#include "widgets/trace_view_toolbar.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

// Waits until the rig has delivered `rows` more human encoder rows: the
// episode then holds real data however slow the machine is today.
bool wait_for_rows(const StreamHub& hub, std::uint64_t rows) {
  const std::uint64_t target = hub.received(StreamKind::HumanEncoders) + rows;
  return QTest::qWaitFor([&] { return hub.received(StreamKind::HumanEncoders) >= target; }, 60000);
}

QPushButton* button(QWidget& window, const char* name) {
  auto* b = window.findChild<QPushButton*>(QString::fromLatin1(name));
  if (b == nullptr) qFatal("no button %s", name);
  return b;
}

// Clicks a session button the way the operator does; fails the test if it is
// disabled (a click on a disabled button does nothing, which would hide a bug).
bool click(QWidget& window, const char* name) {
  QPushButton* b = button(window, name);
  if (!b->isEnabled() || !b->isVisible()) return false;
  QTest::mouseClick(b, Qt::LeftButton);
  return true;
}

}  // namespace

class TstStudioSession : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    // Layout persistence must never touch the real user's settings.
    QVERIFY(settings_dir_.isValid());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir_.path());
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir_.path());
  }

  void recordsLabelsAndDiscardsIntoTheCatalog() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    SessionPanel panel(session);
    panel.setCountdownSeconds(0);
    panel.setOperatorName(QStringLiteral("tester"));
    rig.start();

    QVERIFY(wait_for_rows(rig.hub(), 100));
    panel.requestStart();
    QCOMPARE(panel.state(), SessionPanel::State::Recording);
    QVERIFY(session.recording());
    QVERIFY(wait_for_rows(rig.hub(), 500));
    panel.requestStop();
    QCOMPARE(panel.state(), SessionPanel::State::Idle);
    QVERIFY2(panel.lastResult()->error.isEmpty(), qPrintable(panel.lastResult()->error));
    panel.labelLast(true);
    const QString first = *panel.lastEpisodeUid();

    panel.requestStart();
    QVERIFY(wait_for_rows(rig.hub(), 200));
    panel.requestStop();
    const QString second = *panel.lastEpisodeUid();
    panel.discardLast();
    rig.stop();

    QCOMPARE(panel.episodeCount(), 1);
    QCOMPARE(panel.successCount(), 1);
    QCOMPARE_GT(panel.throughputPer30Min(), 0.0);

    EpisodeFilter filter;
    filter.session_uid = session.session_uid();
    filter.discarded = DiscardedEpisodes::Include;
    const auto episodes = session.catalog().list_episodes(filter);
    QCOMPARE(episodes.size(), std::size_t(2));
    QCOMPARE(QString::fromStdString(episodes[0].uid), first);
    QCOMPARE(episodes[0].status, EpisodeStatus::Complete);
    QCOMPARE(episodes[0].success, std::optional<bool>(true));
    QCOMPARE(episodes[0].operator_name, std::string("tester"));
    QVERIFY(!episodes[0].task.empty());  // the panel's first task
    QCOMPARE(QString::fromStdString(episodes[1].uid), second);
    QCOMPARE(episodes[1].status, EpisodeStatus::Discarded);
    for (const auto& e : episodes) {
      const auto folder = session.root().path() / e.relative_path;
      QVERIFY2(std::filesystem::exists(folder / kEpisodeFile),
               qPrintable(QString::fromStdString(folder.string())));
    }
    // The panel offered exactly the catalog's tasks.
    QCOMPARE(session.tasks().size(), session.catalog().tasks().size());
  }

  // Start, stop, label success and failure, re-record, discard: every step
  // with the main window's real buttons, then the catalog row by row.
  void wholeSessionClickedThroughTheMainWindow() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    MainWindow window(rig.hub(), session, LayoutPersistence::Default);
    window.sessionPanel()->setCountdownSeconds(0);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    rig.start();
    QVERIFY(wait_for_rows(rig.hub(), 100));

    auto* operator_edit = window.findChild<QLineEdit*>(QStringLiteral("operatorEdit"));
    QVERIFY(operator_edit != nullptr);
    QTest::keyClicks(operator_edit, QStringLiteral("ana"));
    auto* task = window.findChild<QComboBox*>(QStringLiteral("taskCombo"));
    auto* object = window.findChild<QComboBox*>(QStringLiteral("objectCombo"));
    QVERIFY(task != nullptr && task->count() > 1);
    QVERIFY(object != nullptr && object->count() > 1);
    task->setCurrentIndex(1);
    object->setCurrentIndex(1);
    const std::string task_name = task->currentData().toString().toStdString();
    const std::string object_name = object->currentData().toString().toStdString();

    SessionPanel& panel = *window.sessionPanel();
    const auto record = [&](std::uint64_t rows) {
      if (!click(window, "startButton")) return false;
      if (panel.state() != SessionPanel::State::Recording || !session.recording()) return false;
      if (button(window, "startButton")->isEnabled() || task->isEnabled()) return false;
      if (!wait_for_rows(rig.hub(), rows)) return false;
      if (!click(window, "stopButton")) return false;
      return panel.state() == SessionPanel::State::Idle && panel.lastResult() &&
             panel.lastResult()->error.isEmpty();
    };
    QStringList uids;
    QVERIFY(record(400));  // A: success
    uids << *panel.lastEpisodeUid();
    QVERIFY(click(window, "successButton"));
    QVERIFY(record(300));  // B: failure
    uids << *panel.lastEpisodeUid();
    QVERIFY(click(window, "failureButton"));
    QVERIFY(record(300));  // C: re-recorded, so discarded, and D started at once
    uids << *panel.lastEpisodeUid();
    QVERIFY(click(window, "reRecordButton"));
    QCOMPARE(panel.state(), SessionPanel::State::Recording);
    QVERIFY(wait_for_rows(rig.hub(), 300));
    QVERIFY(click(window, "stopButton"));
    uids << *panel.lastEpisodeUid();  // D: success
    QVERIFY(click(window, "successButton"));
    QVERIFY(record(300));  // E: discarded
    uids << *panel.lastEpisodeUid();
    QVERIFY(click(window, "discardButton"));
    rig.stop();

    QCOMPARE(panel.episodeCount(), 3);
    QCOMPARE(panel.successCount(), 2);
    QCOMPARE(panel.failureCount(), 1);
    QCOMPARE(uids.removeDuplicates(), 0);

    EpisodeFilter filter;
    filter.session_uid = session.session_uid();
    filter.discarded = DiscardedEpisodes::Include;
    const auto episodes = session.catalog().list_episodes(filter);
    QCOMPARE(episodes.size(), std::size_t(5));
    struct Expected {
      EpisodeStatus status;
      std::optional<bool> success;
    };
    const Expected expected[] = {{EpisodeStatus::Complete, true},
                                 {EpisodeStatus::Complete, false},
                                 {EpisodeStatus::Discarded, std::nullopt},
                                 {EpisodeStatus::Complete, true},
                                 {EpisodeStatus::Discarded, std::nullopt}};
    for (std::size_t i = 0; i < episodes.size(); ++i) {
      const EpisodeRecord& e = episodes[i];
      const QString where =
          QStringLiteral("episode %1 (%2)").arg(i).arg(QString::fromStdString(e.uid));
      QVERIFY2(QString::fromStdString(e.uid) == uids[int(i)], qPrintable(where));
      QVERIFY2(e.status == expected[i].status, qPrintable(where));
      QVERIFY2(e.success == expected[i].success, qPrintable(where));
      QVERIFY2(e.operator_name == "ana", qPrintable(where));
      QVERIFY2(e.task == task_name && e.object == object_name, qPrintable(where));
      if (e.status == EpisodeStatus::Discarded) {
        // Re-record and discard keep the files: the bin can give them back.
        QVERIFY2(e.status_before_discard == EpisodeStatus::Complete, qPrintable(where));
      }
      const auto folder = session.root().path() / e.relative_path;
      QVERIFY2(std::filesystem::exists(folder / kEpisodeFile),
               qPrintable(QString::fromStdString(folder.string())));
    }
    filter.discarded = DiscardedEpisodes::Exclude;
    QCOMPARE(session.catalog().list_episodes(filter).size(), std::size_t(3));
  }

  void mainWindowShowsLiveDataAndWritesAScreenshot() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    MainWindow window(rig.hub(), session, LayoutPersistence::Default);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    rig.start();
    // A whole synthetic grasp (4 s): the robot trace parts from the human one under contact.
    QVERIFY(wait_for_rows(rig.hub(), 4500));
    QTRY_VERIFY_WITH_TIMEOUT(window.fisheyeView()->hasFrame(), 60000);
    // The sim camera reports its lens, so the operator can undistort.
    window.fisheyeView()->setLens(rig.fisheye_lens());
    QVERIFY(window.fisheyeView()->canUndistort());
    QVERIFY(window.fisheyeView()->undistortButton()->isEnabled());
    QTest::mouseClick(window.fisheyeView()->undistortButton(), Qt::LeftButton);
    QCOMPARE(window.fisheyeView()->display(), FisheyeDisplay::Undistorted);
    window.refreshViews();
    window.fisheyeView()->grab();
    QCOMPARE(window.fisheyeView()->shownImage().size(), window.fisheyeView()->imageRect().size());
    QVERIFY(test::colour_variety(window.fisheyeView()->shownImage()) > 50);
    QVERIFY(window.healthPanel()->rowCount() > 0);
    QCOMPARE(window.healthPanel()->cellText(0, HealthPanel::Stream),
             QStringLiteral("human_encoders"));

    const QImage traces = window.traceView()->grab().toImage();
    QVERIFY(test::count_near(traces, traces.rect(), trace_colors::human()) > 500);
    QVERIFY(test::count_near(traces, traces.rect(), trace_colors::robot()) > 200);

    const auto file = std::filesystem::path(data.path().toStdString()) / "shots" / "window.png";
    window.writeScreenshot(file);
    rig.stop();
    QImage written(QString::fromStdString(file.string()));
    QVERIFY(!written.isNull());
    QCOMPARE(written.size(), window.size() * window.devicePixelRatio());
    QVERIFY(test::colour_variety(written) > 50);
  }

  void layoutIsSavedAndRestored() {
    QTemporaryDir data;
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    {
      MainWindow first(rig.hub(), session, LayoutPersistence::Restore);
      first.show();
      QVERIFY(QTest::qWaitForWindowExposed(&first));
      auto* health = first.findChild<QDockWidget*>(QStringLiteral("dock_health"));
      QVERIFY(health != nullptr && health->isVisible());
      health->hide();
      // The trace controls are saved too: side by side, the thumb hidden.
      auto* toolbar = first.findChild<TraceViewToolbar*>();
      QVERIFY(toolbar != nullptr);
      toolbar->arrangementAction(TraceArrangement::SideBySide)->trigger();
      toolbar->groupAction(0)->trigger();
      QCOMPARE(first.traceView()->visibleChannelCount(), 16);
      first.close();  // saves the layout
    }
    {
      MainWindow second(rig.hub(), session, LayoutPersistence::Restore);
      second.show();
      QVERIFY(QTest::qWaitForWindowExposed(&second));
      QVERIFY(!second.findChild<QDockWidget*>(QStringLiteral("dock_health"))->isVisible());
      QVERIFY(second.findChild<QDockWidget*>(QStringLiteral("dock_traces"))->isVisible());
      QCOMPARE(second.traceView()->arrangement(), TraceArrangement::SideBySide);
      QCOMPARE(second.traceView()->visibleChannelCount(), 16);
      QVERIFY(!second.traceView()->channelVisible(0));
      QVERIFY(!second.findChild<TraceViewToolbar*>()->groupAction(0)->isChecked());
      second.resetLayout();
      QVERIFY(second.findChild<QDockWidget*>(QStringLiteral("dock_health"))->isVisible());
    }
    {
      // The default layout ignores what was saved.
      MainWindow fresh(rig.hub(), session, LayoutPersistence::Default);
      fresh.show();
      QVERIFY(QTest::qWaitForWindowExposed(&fresh));
      QVERIFY(fresh.findChild<QDockWidget*>(QStringLiteral("dock_health"))->isVisible());
      QCOMPARE(fresh.traceView()->arrangement(), TraceArrangement::Overlaid);
      QCOMPARE(fresh.traceView()->visibleChannelCount(), 20);
    }
  }

 private:
  QTemporaryDir settings_dir_;
};

QTEST_MAIN(TstStudioSession)
#include "tst_studio_session.moc"
