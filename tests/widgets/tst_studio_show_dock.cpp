// --show-dock NAME: the options collect it (repeatable), the main window
// raises a dock by title or object name and refuses an unknown one, and the
// studio itself exits with an error listing the docks when a name is wrong.
#include <QDockWidget>
#include <QImage>
#include <QProcess>
#include <QScrollArea>
#include <QTemporaryDir>
#include <QtTest>

#include "app/studio/catalog_episode_backend.hpp"
#include "app/studio/main_window.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/studio_options.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/errors.hpp"
#include "widgets/fisheye_view.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

QDockWidget* dock_named(QMainWindow& window, const QString& object_name) {
  return window.findChild<QDockWidget*>(object_name);
}

// The dock's content is on screen: its tab is the current one. (A dock behind
// a tab still says isVisible(); what it shows is nothing.)
bool shown(QDockWidget* dock) {
  QCoreApplication::processEvents();  // the main window lays its tabs out on events
  if (dock == nullptr || dock->widget() == nullptr) return false;
  QWidget* content = dock->widget();
  // Wide panels sit in a scroll area (MainWindow::addDock): look at the panel itself.
  if (auto* scroll = qobject_cast<QScrollArea*>(content); scroll != nullptr && scroll->widget())
    content = scroll->widget();
  return content->isVisible() && !content->visibleRegion().isEmpty();
}

}  // namespace

class TstStudioShowDock : public QObject {
  Q_OBJECT
 private slots:
  void optionIsRepeatableAndWantsAName() {
    const auto o = parse_studio_options(
        {"s", "--show-dock", "3D hands", "--show-dock=Episodes", "--show-dock", "dock_review"});
    QCOMPARE(o.show_docks.size(), std::size_t{3});
    QCOMPARE(QString::fromStdString(o.show_docks[0]), QStringLiteral("3D hands"));
    QCOMPARE(QString::fromStdString(o.show_docks[1]), QStringLiteral("Episodes"));
    QCOMPARE(QString::fromStdString(o.show_docks[2]), QStringLiteral("dock_review"));
    QVERIFY(parse_studio_options({"s"}).show_docks.empty());
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--show-dock"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--show-dock", ""}));
    QVERIFY(QString::fromStdString(studio_usage()).contains(QStringLiteral("--show-dock NAME")));
  }

  void mainWindowRaisesDocksByTitleOrObjectName() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    StudioRig rig("synthetic");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    CatalogEpisodeBackend episodes(session.catalog());
    MainWindow window(rig.hub(), session, LayoutPersistence::Default, &episodes);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QDockWidget* exo = dock_named(window, QStringLiteral("dock_exo"));
    QDockWidget* fisheye = dock_named(window, QStringLiteral("dock_fisheye"));
    QDockWidget* browser = dock_named(window, QStringLiteral("dock_episodes"));
    QDockWidget* health = dock_named(window, QStringLiteral("dock_health"));
    QDockWidget* review = dock_named(window, QStringLiteral("dock_review"));
    QDockWidget* traces = dock_named(window, QStringLiteral("dock_traces"));
    // The default layout: each of these starts behind a tab.
    QVERIFY(shown(fisheye) && !shown(exo));
    QVERIFY(shown(health) && !shown(browser));
    QVERIFY(shown(traces) && !shown(review));

    QVERIFY(window.raiseDock(QStringLiteral("3D hands")));  // by title
    QVERIFY(shown(exo) && !shown(fisheye));
    QVERIFY(window.raiseDock(QStringLiteral("dock_episodes")));  // by object name
    QVERIFY(shown(browser) && !shown(health));
    QVERIFY(window.raiseDock(QStringLiteral("Review")));
    QVERIFY(shown(review) && !shown(traces));
    QVERIFY(shown(exo));  // raising one tab group leaves the others as they were
    QVERIFY(window.raiseDock(QStringLiteral("Fisheye")));
    QVERIFY(shown(fisheye) && !shown(exo));

    // A closed dock comes back.
    exo->close();
    QVERIFY(!exo->isVisible());
    QVERIFY(window.raiseDock(QStringLiteral("3D hands")));
    QVERIFY(shown(exo));

    QVERIFY(!window.raiseDock(QStringLiteral("3d hands")));  // names are exact
    QVERIFY(!window.raiseDock(QStringLiteral("Nope")));
    const QStringList names = window.dockNames();
    for (const char* expected : {"3D hands (dock_exo)", "Episodes (dock_episodes)",
                                 "Review (dock_review)", "Fisheye (dock_fisheye)"}) {
      QVERIFY2(names.contains(QString::fromLatin1(expected)), qPrintable(names.join(", ")));
    }
  }

  void splitDockShowsTheFisheyeAndThe3dHandsAtOnce() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    StudioRig rig("synthetic");
    RecorderSession session(std::filesystem::path(data.path().toStdString()), rig.hub(),
                            rig.name());
    MainWindow window(rig.hub(), session, LayoutPersistence::Default);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QDockWidget* exo = dock_named(window, QStringLiteral("dock_exo"));
    QDockWidget* fisheye = dock_named(window, QStringLiteral("dock_fisheye"));
    QVERIFY(shown(fisheye) && !shown(exo));
    QVERIFY(window.splitDock(QStringLiteral("3D hands")));
    QVERIFY(shown(fisheye) && shown(exo));
    QVERIFY(window.tabifiedDockWidgets(exo).isEmpty());
    // Beside each other, wider than half the column they had (about 255 px each).
    QVERIFY(exo->geometry().left() >= fisheye->geometry().right());
    QVERIFY2(fisheye->width() >= 270 && exo->width() >= 270,
             qPrintable(QStringLiteral("%1 / %2 px").arg(fisheye->width()).arg(exo->width())));
    QVERIFY(window.splitDock(QStringLiteral("dock_exo")));  // already alone: nothing to do
    QVERIFY(shown(fisheye) && shown(exo));
    QVERIFY(!window.splitDock(QStringLiteral("Nope")));
    const auto o = parse_studio_options({"s", "--split-dock", "3D hands"});
    QCOMPARE(o.split_docks, std::vector<std::string>{"3D hands"});
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--split-dock", ""}));
  }

  void studioRefusesAnUnknownDockAndNamesTheValidOnes() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    QProcess studio;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), data.filePath(QStringLiteral("config")));
    studio.setProcessEnvironment(env);
    studio.start(QStringLiteral(SEEDUMI_STUDIO),
                 {QStringLiteral("--rig"), QStringLiteral("synthetic"), QStringLiteral("--data"),
                  data.path(), QStringLiteral("--show-dock"), QStringLiteral("Episodes"),
                  QStringLiteral("--show-dock"), QStringLiteral("Hands in 3D"),
                  QStringLiteral("--quit-after"), QStringLiteral("20")});
    QVERIFY(studio.waitForStarted());
    QVERIFY(studio.waitForFinished(60000));
    const QString err = QString::fromUtf8(studio.readAllStandardError());
    QCOMPARE(studio.exitCode(), 2);
    QVERIFY2(err.contains(QStringLiteral("no dock called 'Hands in 3D'")), qPrintable(err));
    for (const char* dock : {"3D hands", "Episodes", "Review"})
      QVERIFY2(err.contains(QString::fromLatin1(dock)), qPrintable(err));
  }

  void studioScreenshotShowsTheRaisedDock() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    const QString shot = data.filePath(QStringLiteral("episodes.png"));
    QProcess studio;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), data.filePath(QStringLiteral("config")));
    studio.setProcessEnvironment(env);
    studio.start(QStringLiteral(SEEDUMI_STUDIO),
                 {QStringLiteral("--rig"), QStringLiteral("synthetic"), QStringLiteral("--data"),
                  data.path(), QStringLiteral("--show-dock"), QStringLiteral("Episodes"),
                  QStringLiteral("--screenshot"), shot, QStringLiteral("--quit-after"),
                  QStringLiteral("2")});
    QVERIFY(studio.waitForStarted());
    QVERIFY(studio.waitForFinished(60000));
    const QString out = QString::fromUtf8(studio.readAllStandardOutput());
    QVERIFY2(studio.exitCode() == 0,
             qPrintable(out + QString::fromUtf8(studio.readAllStandardError())));
    QVERIFY2(out.contains(QStringLiteral("screenshot: ") + shot), qPrintable(out));
    QVERIFY(!QImage(shot).isNull());
  }
};

QTEST_MAIN(TstStudioShowDock)
#include "tst_studio_show_dock.moc"
