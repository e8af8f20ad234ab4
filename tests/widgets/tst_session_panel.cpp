// SessionPanel click-through against a fake backend: buttons, keys, labels,
// discard, re-record, countdown, counters and throughput.
#include <stdexcept>

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>

#include "tests/widgets/widget_test_util.hpp"
#include "widgets/session_panel.hpp"

using namespace seedumi;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

class FakeBackend final : public SessionBackend {
 public:
  std::vector<SessionChoice> tasks() const override {
    return {{"airpods_insertion", "AirPods case insertion"},
            {"ball_throwing", "Ball basket throwing"}};
  }
  std::vector<SessionChoice> objects() const override {
    return {{"", "none"}, {"rigid_block", "Rigid block"}};
  }
  QString start_episode(const SessionEpisodeRequest& request) override {
    if (fail_start) throw std::runtime_error("staging folder /data/staging is read-only");
    if (recording) throw std::logic_error("fake: start while recording");
    recording = true;
    requests.push_back(request);
    return QStringLiteral("ep-%1").arg(requests.size());
  }
  SessionEpisodeResult stop_episode() override {
    if (!recording) throw std::logic_error("fake: stop while idle");
    recording = false;
    SessionEpisodeResult r;
    r.uid = QStringLiteral("ep-%1").arg(requests.size());
    r.status = QStringLiteral("complete");
    r.duration_s = 42.0;
    stopped.push_back(r.uid);
    return r;
  }
  void set_success(const QString& uid, std::optional<bool> success) override {
    labels.emplace_back(uid, success.value_or(false));
  }
  void discard(const QString& uid) override { discarded.push_back(uid); }

  bool fail_start = false;
  bool recording = false;
  std::vector<SessionEpisodeRequest> requests;
  std::vector<QString> stopped;
  std::vector<std::pair<QString, bool>> labels;
  std::vector<QString> discarded;
};

struct Fixture {
  FakeBackend backend;
  std::int64_t now_ns = 0;
  SessionPanel panel{backend};
  Fixture() {
    panel.setClock([this] { return now_ns; });
    panel.setCountdownSeconds(0);
    panel.resize(420, 560);
  }
  QPushButton* button(const char* name) {
    return panel.findChild<QPushButton*>(QLatin1String(name));
  }
  bool showActive() {
    panel.show();
    panel.activateWindow();
    return QTest::qWaitForWindowActive(&panel);
  }
};

}  // namespace

class TstSessionPanel : public QObject {
  Q_OBJECT
 private slots:
  void clickThroughWithButtonsAndKeys() {
    Fixture f;
    QVERIFY(f.showActive());
    f.panel.setOperatorName(QStringLiteral("alice"));
    QSignalSpy stopped(&f.panel, &SessionPanel::episodeStopped);

    QVERIFY(!f.button("successButton")->isEnabled());  // nothing to label yet
    QTest::mouseClick(f.button("startButton"), Qt::LeftButton);
    QCOMPARE(f.panel.state(), SessionPanel::State::Recording);
    QCOMPARE(f.backend.requests.size(), std::size_t(1));
    QCOMPARE(f.backend.requests[0].task, QStringLiteral("airpods_insertion"));
    QCOMPARE(f.backend.requests[0].operator_name, QStringLiteral("alice"));
    QVERIFY(!f.button("startButton")->isEnabled());
    f.now_ns = 12 * kSecond + 300'000'000;
    QTRY_VERIFY_WITH_TIMEOUT(f.panel.statusText().contains(QStringLiteral("00:12.3")), 10000);

    f.now_ns = 60 * kSecond;
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QCOMPARE(stopped.count(), 1);
    QCOMPARE(f.panel.episodeCount(), 1);
    QCOMPARE(f.panel.lastEpisodeUid(), std::optional<QString>(QStringLiteral("ep-1")));

    QTest::keyClick(&f.panel, Qt::Key_S);
    QCOMPARE(f.panel.successCount(), 1);
    QCOMPARE(f.backend.labels.back(), std::make_pair(QStringLiteral("ep-1"), true));

    f.now_ns = 120 * kSecond;
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QCOMPARE(f.panel.state(), SessionPanel::State::Recording);
    f.now_ns = 180 * kSecond;
    QTest::mouseClick(f.button("stopButton"), Qt::LeftButton);
    QTest::keyClick(&f.panel, Qt::Key_F);
    QCOMPARE(f.panel.episodeCount(), 2);
    QCOMPARE(f.panel.failureCount(), 1);
    QCOMPARE(f.backend.labels.back(), std::make_pair(QStringLiteral("ep-2"), false));

    // One success in 10 minutes of session time: 3 per 30 minutes.
    f.now_ns = 600 * kSecond;
    QCOMPARE(f.panel.throughputPer30Min(), 3.0);
    QTRY_VERIFY_WITH_TIMEOUT(f.panel.throughputText().contains(QStringLiteral("3.0")), 10000);

    // Del discards the last episode once; a second Del has nothing left to discard.
    QTest::keyClick(&f.panel, Qt::Key_Delete);
    QTest::keyClick(&f.panel, Qt::Key_Delete);
    QCOMPARE(f.backend.discarded, std::vector<QString>{QStringLiteral("ep-2")});
    QCOMPARE(f.panel.episodeCount(), 1);
    QCOMPARE(f.panel.failureCount(), 0);
    QCOMPARE(f.panel.successCount(), 1);
    QVERIFY(!f.button("successButton")->isEnabled());  // the last one is in the bin
    QTest::keyClick(&f.panel, Qt::Key_S);
    QCOMPARE(f.panel.successCount(), 1);

    // Re-record: the botched third episode goes to the bin and a fourth starts at once.
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QTest::mouseClick(f.button("reRecordButton"), Qt::LeftButton);
    QCOMPARE(f.backend.discarded.back(), QStringLiteral("ep-3"));
    QCOMPARE(f.panel.state(), SessionPanel::State::Recording);
    QCOMPARE(f.backend.requests.size(), std::size_t(4));
  }

  void delWhileRecordingStopsAndDiscards() {
    Fixture f;
    f.panel.requestStart();
    f.panel.discardLast();
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QCOMPARE(f.backend.stopped.size(), std::size_t(1));
    QCOMPARE(f.backend.discarded, std::vector<QString>{QStringLiteral("ep-1")});
    QCOMPARE(f.panel.episodeCount(), 0);
  }

  void spaceInTheOperatorFieldTypesASpace() {
    Fixture f;
    QVERIFY(f.showActive());
    auto* name = f.panel.findChild<QLineEdit*>(QStringLiteral("operatorEdit"));
    name->setFocus();
    QTest::keyClicks(name, QStringLiteral("ana s"));
    QCOMPARE(name->text(), QStringLiteral("ana s"));
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QVERIFY(f.backend.requests.empty());
  }

  void countdownThenRecords() {
    Fixture f;
    f.panel.setCountdownSeconds(1);
    f.panel.requestStart();
    QCOMPARE(f.panel.state(), SessionPanel::State::CountingDown);
    QVERIFY(f.panel.statusText().contains(QStringLiteral("Starting in 1")));
    QVERIFY(f.backend.requests.empty());
    QTRY_COMPARE_WITH_TIMEOUT(f.panel.state(), SessionPanel::State::Recording, 10000);
    QCOMPARE(f.backend.requests.size(), std::size_t(1));
  }

  void spaceDuringTheCountdownCancels() {
    Fixture f;
    QVERIFY(f.showActive());
    f.panel.setCountdownSeconds(3);
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QCOMPARE(f.panel.state(), SessionPanel::State::CountingDown);
    QTest::keyClick(&f.panel, Qt::Key_Space);
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QTest::qWait(1200);  // the cancelled countdown's timer must not fire a start
    QVERIFY(f.backend.requests.empty());
  }

  void aBackendFailureIsShownInWords() {
    Fixture f;
    f.backend.fail_start = true;
    QSignalSpy failed(&f.panel, &SessionPanel::failed);
    f.panel.requestStart();
    QCOMPARE(f.panel.state(), SessionPanel::State::Idle);
    QCOMPARE(failed.count(), 1);
    QVERIFY(f.panel.messageText().contains(QStringLiteral("read-only")));
    QCOMPARE(f.panel.throughputPer30Min(), 0.0);  // no session time without a start
  }

  // A rig without sim tasks: the catalog task is the Task control; no sim task row.
  void offTheSimTheCatalogTaskIsTheTask() {
    Fixture f;
    f.panel.reloadChoices();
    QVERIFY(f.showActive());
    auto* task = f.panel.findChild<QComboBox*>(QStringLiteral("taskCombo"));
    auto* sim_task = f.panel.findChild<QComboBox*>(QStringLiteral("simTaskCombo"));
    auto* form = f.panel.findChild<QFormLayout*>();
    QVERIFY(task->isVisible() && task->isEnabled());
    QVERIFY(!sim_task->isVisible());
    auto* label = qobject_cast<QLabel*>(form->labelForField(task));
    QVERIFY(label != nullptr && label->isVisible());
    QCOMPARE(label->text(), QStringLiteral("Task"));
  }

  void rendersSomething() {
    Fixture f;
    f.panel.requestStart();
    const QImage shot = f.panel.grab().toImage();
    QVERIFY(test::colour_variety(shot) > 8);
    // The REC badge is red: an operator sees recording from across the room.
    QVERIFY(test::count_near(shot, shot.rect(), QColor(0xc6, 0x28, 0x28), 8) > 200);
  }
};

QTEST_MAIN(TstSessionPanel)
#include "tst_session_panel.moc"
