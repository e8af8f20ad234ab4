// SessionPanel's sim-task and teleoperation side against a fake backend: task and method
// choice reach apply_setup, the task start and the detector's verdict are shown, the episode
// stops when the task's script ends, per-method throughput arithmetic, the e-stop button and
// key reach estop(), Resume is enabled only after a human-stream loss; and the health panel's
// teleoperation figures.
#include <stdexcept>

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QtTest>

#include "tests/widgets/widget_test_util.hpp"
#include "widgets/health_panel.hpp"
#include "widgets/session_panel.hpp"

using namespace seedumi;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

class TaskBackend final : public SessionBackend {
 public:
  std::vector<SessionChoice> tasks() const override {
    return {{"screw_driving", "Screw Driving"},
            {"air_freshener_spray", ""},
            {"ball_throwing", "Ball Basket Throwing"}};
  }
  std::vector<SessionChoice> objects() const override {
    return {{"", "none"}, {"spray_can", "Spray can"}};
  }
  QString start_episode(const SessionEpisodeRequest& r) override {
    last_request = r;
    recording = true;
    finished = false;
    return QStringLiteral("ep-%1").arg(++started);
  }
  SessionEpisodeResult stop_episode() override {
    recording = false;
    SessionEpisodeResult r;
    r.uid = QStringLiteral("ep-%1").arg(started);
    r.status = QStringLiteral("complete");
    r.method = setup.method;
    if (!setup.sim_task.isEmpty())
      r.verdict = SessionVerdict{QStringLiteral("spray_press"),
                                 next_success ? VerdictOutcome::Success : VerdictOutcome::Failure,
                                 QStringLiteral("pressed 3.4 mm (>= 3.0 mm) for 0.40 s")};
    return r;
  }
  void set_success(const QString&, std::optional<bool>) override {}
  void discard(const QString&) override {}
  std::vector<SessionChoice> sim_tasks() const override {
    return {{"spray", "Spray can", "air_freshener_spray", "spray_can"},
            {"ball", "Ball into basket", "ball_throwing", ""},
            {"wipe", "Wipe the table", "table_cleaning", ""}};
  }
  std::vector<SessionMappingChoice> teleop_mappings() const override {
    return {{"p_plus-1", "P+ p_plus-1", MappingChoiceKind::Learned},
            {"sim-ideal-debug", "", MappingChoiceKind::SimIdealDebug}};
  }
  void apply_setup(const SessionSetup& s) override {
    if (s.sim_task == QLatin1String("wipe") && refuse_wipe)
      throw std::runtime_error("wipe scene missing");
    setup = s;
    ++applied;
    state = s.method == CollectionMethod::Teleoperation ? TeleopLinkState::Running
                                                        : TeleopLinkState::Off;
  }
  std::optional<SessionTaskStart> task_start() const override {
    if (setup.sim_task.isEmpty()) return std::nullopt;
    return SessionTaskStart{setup.sim_task, 3, 12345, {QStringLiteral("spray_can  x 0.452 m")}};
  }
  bool task_demo_finished() const override { return finished; }
  SessionSetup current_setup() const override { return setup; }
  TeleopLinkState teleop_state() const override { return state; }
  void estop() override {
    ++estops;
    state = TeleopLinkState::Stopped;
  }
  void request_resume() override {
    ++resumes;
    state = TeleopLinkState::Running;
  }

  SessionSetup setup;
  SessionEpisodeRequest last_request;
  int applied = 0;
  int started = 0;
  int estops = 0;
  int resumes = 0;
  bool recording = false;
  bool finished = false;
  bool next_success = true;
  bool refuse_wipe = false;
  TeleopLinkState state = TeleopLinkState::Off;
};

struct Fixture {
  TaskBackend backend;
  std::int64_t now_ns = 0;
  SessionPanel panel{backend};
  Fixture() {
    panel.setClock([this] { return now_ns; });
    panel.setCountdownSeconds(0);
    panel.resize(460, 760);
  }
  QPushButton* button(const char* name) {
    return panel.findChild<QPushButton*>(QLatin1String(name));
  }
  QComboBox* combo(const char* name) { return panel.findChild<QComboBox*>(QLatin1String(name)); }
  void recordOne(double seconds) {
    panel.requestStart();
    now_ns += static_cast<std::int64_t>(seconds * kSecond);
    panel.requestStop();
  }
};

SessionSetup teleop_setup(const char* task) {
  SessionSetup s;
  s.sim_task = QString::fromLatin1(task);
  s.method = CollectionMethod::Teleoperation;
  s.mapping_uid = QStringLiteral("p_plus-1");
  return s;
}

}  // namespace

class TstSessionPanelTask : public QObject {
  Q_OBJECT
 private slots:
  void pickers_show_what_the_rig_runs_and_the_catalog_task_follows() {
    // The rig already runs spray in teleoperation (a task rig file, --task, --method).
    TaskBackend backend;
    backend.setup = teleop_setup("spray");
    SessionPanel panel(backend);
    auto* sim_task = panel.findChild<QComboBox*>(QStringLiteral("simTaskCombo"));
    auto* method = panel.findChild<QComboBox*>(QStringLiteral("methodCombo"));
    auto* mapping = panel.findChild<QComboBox*>(QStringLiteral("mappingCombo"));
    auto* task = panel.findChild<QComboBox*>(QStringLiteral("taskCombo"));
    auto* object = panel.findChild<QComboBox*>(QStringLiteral("objectCombo"));
    QCOMPARE(backend.applied, 0);  // shown, not rebuilt
    QCOMPARE(sim_task->currentData().toString(), QStringLiteral("spray"));
    QCOMPARE(method->currentData().toInt(), int(CollectionMethod::Teleoperation));
    QCOMPARE(mapping->currentText(), QStringLiteral("P+ p_plus-1"));
    QCOMPARE(panel.setup().sim_task, QStringLiteral("spray"));
    // The sim task records as its catalog task and object: the pickers say so and are locked.
    QCOMPARE(task->currentData().toString(), QStringLiteral("air_freshener_spray"));
    QVERIFY(!task->isEnabled());
    QVERIFY(task->toolTip().contains(QStringLiteral("spray")));
    QCOMPARE(object->currentData().toString(), QStringLiteral("spray_can"));
    QVERIFY(!object->isEnabled());
    // One Task control: the sim task's row, labelled Task; the catalog row is hidden.
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto* form = panel.findChild<QFormLayout*>();
    QVERIFY(form != nullptr);
    const auto label_of = [&](QWidget* field) {
      auto* label = qobject_cast<QLabel*>(form->labelForField(field));
      return label != nullptr ? label->text() : QString();
    };
    QVERIFY(sim_task->isVisible());
    QCOMPARE(label_of(sim_task), QStringLiteral("Task"));
    QVERIFY(!task->isVisible());
    // Another sim task moves the catalog task with it; a task without an object frees Object.
    SessionSetup ball;
    ball.sim_task = QStringLiteral("ball");
    panel.chooseSetup(ball);
    QCOMPARE(task->currentData().toString(), QStringLiteral("ball_throwing"));
    QVERIFY(!task->isEnabled());
    QVERIFY(object->isEnabled());
    QVERIFY(!task->isVisible());
    // None: the operator picks the catalog task again, shown as what the episodes record as.
    panel.chooseSetup(SessionSetup{});
    QVERIFY(task->isEnabled());
    QVERIFY(task->isVisible());
    QCOMPARE(label_of(task), QStringLiteral("Records as"));
    QVERIFY(sim_task->isVisible());
    task->setCurrentIndex(task->findData(QStringLiteral("screw_driving")));
    panel.setCountdownSeconds(0);
    panel.requestStart();
    QCOMPARE(backend.last_request.task, QStringLiteral("screw_driving"));
    panel.requestStop();
  }

  void task_and_method_choice_reach_the_backend() {
    Fixture f;
    QComboBox* task = f.combo("simTaskCombo");
    QVERIFY(task != nullptr);
    QCOMPARE(task->count(), 4);  // none + three tasks
    QCOMPARE(task->itemData(0).toString(), QString());
    f.panel.chooseSetup(teleop_setup("ball"));
    QCOMPARE(f.backend.setup.sim_task, QStringLiteral("ball"));
    QCOMPARE(f.backend.setup.method, CollectionMethod::Teleoperation);
    QCOMPARE(f.backend.setup.mapping_uid, QStringLiteral("p_plus-1"));
    QCOMPARE(f.backend.setup.mapping_kind, MappingChoiceKind::Learned);
    QVERIFY(f.panel.taskStartText().contains(QStringLiteral("seed 12345")));
    QVERIFY(f.panel.taskStartText().contains(QStringLiteral("spray_can")));
    // The debug mapping is labelled as such and chosen as its own kind.
    QComboBox* mapping = f.combo("mappingCombo");
    QVERIFY(mapping->itemText(1).contains(QStringLiteral("DEBUG")));
    SessionSetup debug = teleop_setup("ball");
    debug.mapping_uid = QStringLiteral("sim-ideal-debug");
    debug.mapping_kind = MappingChoiceKind::SimIdealDebug;
    f.panel.chooseSetup(debug);
    QCOMPARE(f.backend.setup.mapping_kind, MappingChoiceKind::SimIdealDebug);
  }

  void a_refused_setup_keeps_the_previous_one() {
    Fixture f;
    f.backend.refuse_wipe = true;
    SessionSetup spray;
    spray.sim_task = QStringLiteral("spray");
    f.panel.chooseSetup(spray);
    SessionSetup wipe;
    wipe.sim_task = QStringLiteral("wipe");
    f.panel.chooseSetup(wipe);
    QCOMPARE(f.backend.setup.sim_task, QStringLiteral("spray"));
    QCOMPARE(f.panel.setup().sim_task, QStringLiteral("spray"));
    QCOMPARE(f.combo("simTaskCombo")->currentData().toString(), QStringLiteral("spray"));
    QVERIFY(f.panel.messageText().contains(QStringLiteral("wipe scene missing")));
  }

  void verdict_is_shown_and_labels_the_episode() {
    Fixture f;
    SessionSetup spray;
    spray.sim_task = QStringLiteral("spray");
    f.panel.chooseSetup(spray);
    f.backend.next_success = false;
    f.recordOne(10.0);
    QVERIFY(f.panel.verdictText().contains(QStringLiteral("FAILURE")));
    QVERIFY(f.panel.verdictText().contains(QStringLiteral("spray_press")));
    QVERIFY(f.panel.verdictText().contains(QStringLiteral("pressed 3.4 mm")));
    QCOMPARE(f.panel.lastEpisodeSuccess(), std::optional<bool>(false));
    QCOMPARE(f.panel.failureCount(), 1);
  }

  void the_episode_stops_when_the_task_script_ends() {
    Fixture f;
    SessionSetup spray;
    spray.sim_task = QStringLiteral("spray");
    f.panel.chooseSetup(spray);
    f.panel.requestStart();
    QCOMPARE(f.panel.state(), SessionPanel::State::Recording);
    f.panel.pollBackend();
    QCOMPARE(f.panel.state(), SessionPanel::State::Recording);
    f.backend.finished = true;
    f.panel.pollBackend();
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QCOMPARE(f.panel.successCount(), 1);
  }

  void throughput_per_method() {
    Fixture f;
    SessionSetup human;
    human.sim_task = QStringLiteral("spray");
    f.panel.chooseSetup(human);
    // Human demo: 2 successes, 1 failure in 6 minutes of wall time.
    f.recordOne(60.0);
    f.now_ns += 60 * kSecond;
    f.backend.next_success = false;
    f.recordOne(60.0);
    f.backend.next_success = true;
    f.now_ns += 60 * kSecond;
    f.recordOne(60.0);
    f.now_ns += 60 * kSecond;
    QCOMPARE(f.panel.methodElapsedS(CollectionMethod::HumanDemo), 360.0);
    QCOMPARE(f.panel.methodSuccessCount(CollectionMethod::HumanDemo), 2);
    QCOMPARE(f.panel.methodThroughputPer30Min(CollectionMethod::HumanDemo), 10.0);
    // Teleoperation: 1 success in 3 minutes; the human clock stops meanwhile.
    f.panel.chooseSetup(teleop_setup("spray"));
    f.recordOne(120.0);
    f.now_ns += 60 * kSecond;
    QCOMPARE(f.panel.methodElapsedS(CollectionMethod::HumanDemo), 360.0);
    QCOMPARE(f.panel.methodElapsedS(CollectionMethod::Teleoperation), 180.0);
    QCOMPARE(f.panel.methodThroughputPer30Min(CollectionMethod::Teleoperation), 10.0);
    QCOMPARE(f.panel.methodThroughputPer30Min(CollectionMethod::HumanDemo), 10.0);
    f.panel.pollBackend();
    QVERIFY(f.panel.methodThroughputText().contains(QStringLiteral("teleoperation 10.0")));
    // A discarded success no longer counts.
    f.panel.discardLast();
    QCOMPARE(f.panel.methodThroughputPer30Min(CollectionMethod::Teleoperation), 0.0);
  }

  void estop_button_and_key_reach_the_backend() {
    Fixture f;
    f.panel.chooseSetup(teleop_setup("spray"));
    QPushButton* estop = f.button("estopButton");
    QVERIFY(estop != nullptr);
    f.panel.show();
    QVERIFY(estop->isVisible());
    QTest::mouseClick(estop, Qt::LeftButton);
    QCOMPARE(f.backend.estops, 1);
    QVERIFY(f.panel.teleopStateText().contains(QStringLiteral("STOPPED")));
    f.panel.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&f.panel));
    QTest::keyClick(&f.panel, Qt::Key_F12);
    QCOMPARE(f.backend.estops, 2);
  }

  void resume_is_enabled_only_after_a_stream_loss() {
    Fixture f;
    f.panel.chooseSetup(teleop_setup("spray"));
    QPushButton* resume = f.button("resumeButton");
    QVERIFY(!f.panel.resumeEnabled());
    QTest::mouseClick(resume, Qt::LeftButton);
    QCOMPARE(f.backend.resumes, 0);
    f.backend.state = TeleopLinkState::StreamLost;
    f.panel.pollBackend();
    QVERIFY(f.panel.resumeEnabled());
    QVERIFY(f.panel.teleopStateText().contains(QStringLiteral("STREAM LOST")));
    QTest::mouseClick(resume, Qt::LeftButton);
    QCOMPARE(f.backend.resumes, 1);
    QVERIFY(!f.panel.resumeEnabled());
  }

  void health_panel_shows_teleop_figures() {
    HealthPanel panel;
    QVERIFY(!panel.teleopVisible());
    HealthSnapshot h;
    TeleopHealth t;
    t.state = QStringLiteral("human stream lost");
    t.mapping = QStringLiteral("p_plus-1 (learned)");
    t.level = HealthRowLevel::Warning;
    t.sample_to_command = {900, 0.08, 0.31};
    t.command_to_response = {40, 7.2, 9.05};
    t.studio_added = {900, 0.05, 0.27};
    t.stream_losses = 1;
    t.guard_clamped = 4;
    h.teleop = t;
    panel.setHealth(h);
    QVERIFY(panel.teleopVisible());
    const QString text = panel.teleopText();
    QVERIFY2(text.contains(QStringLiteral("p50 0.08 ms  p99 0.31 ms")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("p50 7.20 ms  p99 9.05 ms")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("studio added  p99 0.27 ms")), qPrintable(text));
    QVERIFY(text.contains(QStringLiteral("stream losses 1")));
    QVERIFY(text.contains(QStringLiteral("clamped 4")));
    panel.setHealth({});
    QVERIFY(!panel.teleopVisible());
  }
};

QTEST_MAIN(TstSessionPanelTask)
#include "tst_session_panel_task.moc"
