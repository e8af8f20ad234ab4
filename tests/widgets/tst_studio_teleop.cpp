// The studio's task and teleoperation path on the simulated rig: StudioRig rebuilt for a task
// scene and for teleoperation (and back), and a short live teleoperation started the way
// `seedumi-studio --method teleop --mapping UID` starts it, through a mapping that
// `seedumi calibrate all --scale tiny --save` made: the robot hand follows that mapping (not the
// sim's ideal one), the Health panel's teleoperation figures fill, and F12 stops it.
#include <algorithm>
#include <filesystem>

#include <QComboBox>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "app/studio/live_adapters.hpp"
#include "app/studio/main_window.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/studio_rig.hpp"
#include "app/studio/task_scene_props.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"
#include "core/time/clock.hpp"
#include "drivers/sim/tasks/task_spec.hpp"
#include "widgets/health_panel.hpp"
#include "widgets/session_panel.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

bool wait_for_rows(const StreamHub& hub, std::uint64_t rows) {
  const std::uint64_t target = hub.received(StreamKind::HumanEncoders) + rows;
  return QTest::qWaitFor([&] { return hub.received(StreamKind::HumanEncoders) >= target; }, 60000);
}

std::string task_rig_file(const char* task) {
  return (default_task_file(task).parent_path().parent_path().parent_path() / "rigs" /
          ("sim-task-" + std::string(task) + ".json"))
      .string();
}

RobotDrive drive_of(StudioRig& rig) {
  return rig.sim_rig()->config().drive;
}

// Median over the newest `count` robot command rows of the distance (max over joints, rad) to
// the nearest output `mapper` gives for the human rows of the 100 ms before the command: how
// closely the robot hand's commands follow that mapping of the operator's stream.
double median_distance_to(TeleopMapper& mapper, const HistorySnapshot& human,
                          const HistorySnapshot& commands, std::size_t count) {
  mapper.reset();
  std::vector<JointVector> out(human.rows());
  std::vector<bool> valid(human.rows(), false);
  for (std::size_t i = 0; i < human.rows(); ++i) {
    TimedEncoderReading r;
    r.t_s = static_cast<double>(i) * 1e-3;  // the sim's exoskeleton samples every 1 ms
    for (std::size_t j = 0; j < kJointCount; ++j) r.encoder_rad[j] = human.value(i, j);
    if (const auto q = mapper.command(r)) {
      out[i] = *q;
      valid[i] = i >= 50;  // past the history's warm-up
    }
  }
  std::vector<double> distances;
  for (std::size_t c = commands.rows() - std::min(count, commands.rows()); c < commands.rows();
       ++c) {
    const TimeNs tc = commands.t_host_ns[c];
    double best = 1e9;
    for (std::size_t i = 0; i < human.rows(); ++i) {
      if (!valid[i] || human.t_host_ns[i] > tc || human.t_host_ns[i] < tc - 100'000'000) continue;
      double d = 0.0;
      for (std::size_t j = 0; j < kJointCount; ++j)
        d = std::max(d, std::abs(double(commands.value(c, j)) - out[i][j]));
      best = std::min(best, d);
    }
    if (best < 1e9) distances.push_back(best);
  }
  if (distances.size() < count / 2) return 1e9;  // too few matched: fail loudly below
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

}  // namespace

class TstStudioTeleop : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(data_.isValid());
    QProcess cli;
    cli.start(QStringLiteral(SEEDUMI_CLI),
              {QStringLiteral("--data"), data_.path(), QStringLiteral("--json"),
               QStringLiteral("calibrate"), QStringLiteral("all"), QStringLiteral("--rig"),
               QStringLiteral("sim"), QStringLiteral("--scale"), QStringLiteral("tiny"),
               QStringLiteral("--save")});
    QVERIFY(cli.waitForFinished(600000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    const QJsonObject out = QJsonDocument::fromJson(cli.readAllStandardOutput()).object();
    uid_ = out[QStringLiteral("saved")].toObject()[QStringLiteral("uid")].toString().toStdString();
    QVERIFY(!uid_.empty());
  }

  void rebuildFollowsTheTaskAndTheMethod() {
    StudioRig rig("sim");
    QVERIFY(rig.is_sim());
    QCOMPARE(rig.running_task(), std::string());
    rig.start();
    QVERIFY(wait_for_rows(rig.hub(), 50));

    rig.rebuild("wipe", StudioRobotDrive::RigDefault);
    QCOMPARE(rig.name(), std::string("sim-task-wipe"));
    QCOMPARE(rig.running_task(), std::string("wipe"));
    QCOMPARE(drive_of(rig), RobotDrive::MirrorHuman);
    QVERIFY(wait_for_rows(rig.hub(), 50));  // started again: it was running
    QCOMPARE(rig.sim_rig()->task_status().task, std::string("wipe"));

    rig.rebuild("wipe", StudioRobotDrive::Teleoperation);
    QCOMPARE(drive_of(rig), RobotDrive::External);
    QVERIFY(wait_for_rows(rig.hub(), 50));

    // A task that has no rig file is refused and the rig in use stays, still running.
    QVERIFY_THROWS_EXCEPTION(ConfigError, rig.rebuild("juggle", StudioRobotDrive::RigDefault));
    QCOMPARE(rig.running_task(), std::string("wipe"));
    QVERIFY(wait_for_rows(rig.hub(), 50));

    rig.rebuild("", StudioRobotDrive::RigDefault);
    QCOMPARE(rig.running_task(), std::string());
    QCOMPARE(rig.name(), std::string("sim"));
    QCOMPARE(drive_of(rig), RobotDrive::MirrorHuman);
    rig.stop();
  }

  void aTaskRigFileStartsOnItsTaskAndNoneLeavesIt() {
    StudioRig rig(task_rig_file("spray"));
    QCOMPARE(rig.running_task(), std::string("spray"));
    QTemporaryDir dir;
    RecorderSession session(std::filesystem::path(dir.path().toStdString()), rig.hub(), rig.name());
    session.attach_rig(&rig);
    QCOMPARE(session.current_setup().sim_task, QStringLiteral("spray"));
    QCOMPARE(session.current_setup().method, CollectionMethod::HumanDemo);
    // "none" on a task rig file is the calibration schedule, not the same task again.
    session.apply_setup(SessionSetup{});
    QCOMPARE(rig.running_task(), std::string());
    SessionSetup spray;
    spray.sim_task = QStringLiteral("spray");
    session.apply_setup(spray);
    QCOMPARE(rig.name(), std::string("sim-task-spray"));
    QCOMPARE(rig.running_task(), std::string("spray"));
  }

  // The Session panel switches the sim task: the status line and the next episode's header name
  // the task's rig file, not the one the studio started on; the 3D view gets the operator's
  // task objects (a human demo records the operator's side).
  void aPanelSwitchNamesTheNewRigInTheStatusLineAndTheEpisode() {
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data_.path().toStdString()), rig.hub(),
                            rig.name());
    session.attach_rig(&rig);
    StudioSceneProps props(rig);
    MainWindow window(rig.hub(), session, LayoutPersistence::Default);
    window.setStatusLineSource(
        [&rig] { return QStringLiteral("Rig: %1").arg(QString::fromStdString(rig.name())); });
    window.sessionPanel()->reloadSetupChoices();
    rig.start();
    QCOMPARE(window.statusLineText(), QStringLiteral("Rig: sim"));
    QVERIFY(props.poll().empty());  // the calibration schedule has no task objects

    SessionSetup spray;
    spray.sim_task = QStringLiteral("spray");
    window.sessionPanel()->chooseSetup(spray);
    QCOMPARE(window.sessionPanel()->setup().sim_task, QStringLiteral("spray"));
    QCOMPARE(window.statusLineText(), QStringLiteral("Rig: sim-task-spray"));
    QCOMPARE(session.rig_name(), std::string("sim-task-spray"));
    QVERIFY(wait_for_rows(rig.hub(), 50));
    const SceneProps shown = props.poll();
    QVERIFY(shown.shapes.size() >= 3);  // table, can, cap, button
    QVERIFY(QString::fromStdString(shown.caption).contains(QStringLiteral("operator")));

    window.sessionPanel()->setCountdownSeconds(0);
    window.sessionPanel()->requestStart();
    QCOMPARE(window.sessionPanel()->state(), SessionPanel::State::Recording);
    QVERIFY(wait_for_rows(rig.hub(), 300));
    window.sessionPanel()->requestStop();
    const std::optional<SessionEpisodeResult> result = window.sessionPanel()->lastResult();
    QVERIFY(result);
    const EpisodeReader reader =
        EpisodeReader::open(std::filesystem::path(result->folder.toStdString()) / kEpisodeFile);
    QCOMPARE(reader.header().header.rig, std::string("sim-task-spray"));
    rig.stop();
  }

  // Teleoperation through a learned mapping on a task (the rig's RobotDrive::External and the
  // teleop loop): the episode is a teleoperation episode with the mapping's uid, labelled by
  // the detector judging the robot's simulation; the 3D view shows the robot's task objects.
  void teleoperationOnATaskRecordsTheRobotSideWithTheMapping() {
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data_.path().toStdString()), rig.hub(),
                            rig.name());
    session.attach_rig(&rig);
    StudioSceneProps props(rig);
    rig.start();
    const auto options =
        parse_studio_options({"s", "--task", "spray", "--method", "teleop", "--mapping", uid_});
    const std::optional<SessionSetup> setup = session_setup_from_options(options, session);
    QVERIFY(setup);
    QCOMPARE(setup->mapping_kind, MappingChoiceKind::Learned);
    session.apply_setup(*setup);
    QCOMPARE(drive_of(rig), RobotDrive::External);  // the rig judges the robot's side then
    QVERIFY(rig.teleop() != nullptr);
    QCOMPARE(session.rig_name(), std::string("sim-task-spray"));
    QVERIFY(wait_for_rows(rig.hub(), 200));
    const SceneProps shown = props.poll();
    QVERIFY(!shown.empty());
    QVERIFY(QString::fromStdString(shown.caption).contains(QStringLiteral("robot")));

    const QString uid = session.start_episode({QString(), QString(), QStringLiteral("t")});
    QVERIFY(wait_for_rows(rig.hub(), 800));
    const SessionEpisodeResult result = session.stop_episode();
    QCOMPARE(result.uid, uid);
    QCOMPARE(result.method, CollectionMethod::Teleoperation);
    QVERIFY(result.verdict);
    QCOMPARE(result.verdict->detector, QStringLiteral("spray_press"));
    const std::optional<EpisodeRecord> record = session.catalog().get_episode(uid.toStdString());
    QVERIFY(record);
    QCOMPARE(record->kind, EpisodeKind::Teleoperation);
    QCOMPARE(record->mapping_uid, uid_);
    QCOMPARE(record->task, std::string("air_freshener_spray"));
    QVERIFY(record->success);
    QCOMPARE(*record->success, result.verdict->outcome == VerdictOutcome::Success);
    QVERIFY(QString::fromStdString(record->notes).contains(QStringLiteral("spray_press")));
    const EpisodeReader reader =
        EpisodeReader::open(std::filesystem::path(result.folder.toStdString()) / kEpisodeFile);
    QCOMPARE(reader.header().header.rig, std::string("sim-task-spray"));
    QCOMPARE(reader.header().header.mapping_uid, uid_);
    rig.stop();
  }

  void liveTeleoperationFollowsTheMappingUntilF12() {
    StudioRig rig("sim");
    RecorderSession session(std::filesystem::path(data_.path().toStdString()), rig.hub(),
                            rig.name());
    session.attach_rig(&rig);
    MainWindow window(rig.hub(), session, LayoutPersistence::Default);
    window.setTeleopHealthSource([&rig] { return teleop_health(rig); });
    window.sessionPanel()->reloadSetupChoices();
    rig.start();
    // As `seedumi-studio --method teleop --mapping UID` does.
    const auto options = parse_studio_options({"s", "--method", "teleop", "--mapping", uid_});
    const std::optional<SessionSetup> setup = session_setup_from_options(options, session);
    QVERIFY(setup);
    session.apply_setup(*setup);
    window.sessionPanel()->reloadSetupChoices();
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));

    // The panel says what drives the robot: teleoperation, through this mapping, and whether it
    // failed validation (a tiny-scale run may pass or fail; the catalog's verdict decides).
    auto* mapping = window.sessionPanel()->findChild<QComboBox*>(QStringLiteral("mappingCombo"));
    QVERIFY(mapping->currentText().contains(QString::fromStdString(uid_)));
    const auto stored = session.catalog().get_mapping(uid_);
    QVERIFY(stored.has_value());
    QCOMPARE(mapping->currentText().contains(QStringLiteral("FAILED validation")),
             stored->validation == MappingValidation::Failed);
    QCOMPARE(window.sessionPanel()->setup().method, CollectionMethod::Teleoperation);
    QVERIFY(rig.teleop() != nullptr);
    QCOMPARE(rig.teleop()->stats().mapping_uid, uid_);
    QCOMPARE(rig.teleop()->stats().mapping, TeleopMapping::Learned);

    QVERIFY(QTest::qWaitFor(
        [&] {
          const TeleopStats s = rig.teleop()->stats();
          return s.commands_sent > 1500 && s.command_to_response.count > 0;
        },
        60000));
    QCOMPARE(rig.teleop()->state(), TeleopState::Running);

    // The hand's commands are the learned mapping of the operator's stream, and clearly not
    // what the sim's ideal mapping (the built-in mirror) would have commanded.
    const TimeNs since = monotonic_now_ns() - 1'500'000'000;
    const HistorySnapshot human =
        rig.hub().history(StreamKind::HumanEncoders).snapshot_since(since);
    const HistorySnapshot commands =
        rig.hub().history(StreamKind::RobotCommands).snapshot_since(since + 300'000'000);
    QVERIFY(human.rows() > 1000);
    auto learned = load_learned_teleop_mapper(session.root(), session.catalog(), uid_);
    auto ideal = sim_ideal_debug_mapper(kDefaultRobotExoSeed);
    const double to_learned = median_distance_to(*learned, human, commands, 500);
    const double to_ideal = median_distance_to(*ideal, human, commands, 500);
    qInfo(
        "median distance of the hand's commands: to the learned mapping %.4f rad, to the "
        "ideal one %.4f rad",
        to_learned, to_ideal);
    QVERIFY(to_learned < 0.05);
    QVERIFY(to_ideal > 3.0 * to_learned);

    // The Health panel's teleoperation block shows figures, not placeholders.
    window.refreshViews();
    HealthPanel* health = window.healthPanel();
    QVERIFY(health->teleopVisible());
    const QString text = health->teleopText();
    QVERIFY(text.contains(QString::fromStdString(uid_)));
    QVERIFY(text.contains(QStringLiteral("sample\u2192command  p50")));
    QVERIFY(text.contains(QStringLiteral("command\u2192response  p50")));
    QVERIFY(!text.contains(QStringLiteral("no samples yet")));

    // F12 from the main window: the loop is e-stopped and the panel and Health say so.
    window.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QTest::keyClick(&window, Qt::Key_F12);
    QVERIFY(QTest::qWaitFor([&] { return rig.teleop()->state() == TeleopState::EStopped; }, 5000));
    QVERIFY(QTest::qWaitFor([&] { return rig.teleop()->stats().guard.counters.estops > 0; }, 5000));
    window.sessionPanel()->pollBackend();
    QVERIFY(window.sessionPanel()->teleopStateText().contains(QStringLiteral("STOPPED")));
    window.refreshViews();
    QVERIFY(health->teleopText().contains(QStringLiteral("estopped")));
    const std::uint64_t sent = rig.teleop()->stats().commands_sent;
    QTest::qWait(200);
    QCOMPARE(rig.teleop()->stats().commands_sent, sent);  // nothing is commanded any more
    rig.stop();
  }

 private:
  QTemporaryDir data_;
  std::string uid_;
};

QTEST_MAIN(TstStudioTeleop)
#include "tst_studio_teleop.moc"
