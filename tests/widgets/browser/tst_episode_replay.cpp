// Paired replay from the browser with the launcher double: only finished
// human demos go, the user confirms, progress is shown, Cancel works, and the
// robot replays appear in the table linked to their sources.
#include <memory>

#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QToolButton>
#include <QtTest>

#include "tests/widgets/browser/browser_test_catalog.hpp"
#include "tests/widgets/browser/fake_replay_launcher.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/browser/episode_table_model.hpp"

using namespace seedumi;
using namespace seedumi::test;

namespace {

template <typename T>
T* child(const QWidget& w, const char* name) {
  T* found = w.findChild<T*>(QLatin1String(name));
  if (found == nullptr) qFatal("no child widget named %s", name);
  return found;
}

QString cell(const EpisodeBrowser& b, const std::string& uid, int column) {
  const auto row = b.model()->rowOf(uid);
  return row ? b.model()->index(*row, column).data().toString() : QStringLiteral("<no row>");
}

}  // namespace

class TstEpisodeReplay : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    data_ = std::make_unique<BrowserTestCatalog>();
    launcher_ = std::make_unique<FakeReplayLauncher>(data_->catalog());
    browser_ = std::make_unique<EpisodeBrowser>(data_->backend());
    browser_->setRefreshIntervalMs(0);
    browser_->setReplayLauncher(launcher_.get());
    browser_->setConfirmation([this](const QString& question) {
      questions_ << question;
      return answer_;
    });
    browser_->resize(1100, 500);
    browser_->show();
    QVERIFY(QTest::qWaitForWindowExposed(browser_.get()));
    questions_.clear();
    answer_ = true;
  }
  void cleanup() {
    browser_.reset();
    launcher_.reset();
    data_.reset();
  }

  void replaysWithProgressCancelAndLinks() {
    EpisodeBrowser& b = *browser_;
    auto* progress = child<QProgressBar>(b, "replay_progress");
    auto* status = child<QLabel>(b, "replay_status");
    auto* cancel = child<QPushButton>(b, "replay_cancel");
    QVERIFY(!progress->isVisible());

    b.selectUids({"ep-h1", "ep-h2", "ep-h3", "ep-b1"});  // babbling is skipped
    QTest::mouseClick(child<QToolButton>(b, "button_replay"), Qt::LeftButton);
    QCOMPARE(questions_.size(), 1);
    QVERIFY2(questions_[0].contains(QStringLiteral("3 human episodes")), qPrintable(questions_[0]));
    QVERIFY(questions_[0].contains(QStringLiteral("map-test-1")));
    QVERIFY(questions_[0].contains(QStringLiteral("1 selected episode")));
    QVERIFY(launcher_->running());
    QCOMPARE(launcher_->pending().size(), std::size_t(3));
    QVERIFY(b.replayRunning());
    QVERIFY(progress->isVisible() && cancel->isVisible() && cancel->isEnabled());
    QCOMPARE(progress->value(), 0);
    QVERIFY(!b.action(BrowserAction::Replay)->isEnabled());  // one batch at a time

    launcher_->step();
    QCOMPARE(progress->value(), 333);
    QVERIFY2(status->text().contains(QStringLiteral("2 of 3")), qPrintable(status->text()));
    // Newest first, as shown: ep-h3 went first. Its replay is in the table at once, linked both
    // ways.
    QCOMPARE(cell(b, "rp-ep-h3", EpisodeTableModel::kLink), QStringLiteral("\u2190 ep-h3"));
    QCOMPARE(cell(b, "rp-ep-h3", EpisodeTableModel::kKind), QStringLiteral("robot replay"));
    QCOMPARE(cell(b, "ep-h3", EpisodeTableModel::kLink), QStringLiteral("\u2192 1 replay"));
    QCOMPARE(cell(b, "ep-h2", EpisodeTableModel::kLink), QString());

    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(launcher_->cancel_requested());
    QVERIFY(!cancel->isEnabled());
    QVERIFY(status->text().contains(QStringLiteral("Cancelling")));
    QVERIFY(progress->isVisible());  // until the robot has stopped
    launcher_->step();               // the episode in progress ends, then the batch stops
    QVERIFY(!launcher_->running());
    QVERIFY(!b.replayRunning());
    QVERIFY(!progress->isVisible());
    QVERIFY2(b.messageText().contains(QStringLiteral("cancelled after 2 of 3")),
             qPrintable(b.messageText()));
    QVERIFY(b.action(BrowserAction::Replay)->isEnabled());

    // Two replays in the catalog, each linked to its source; the third never ran.
    std::size_t linked = 0;
    for (const char* human : {"ep-h1", "ep-h2", "ep-h3"}) {
      const auto links = data_->catalog().replays_of(human);
      linked += links.size();
      for (const ReplayLink& l : links) {
        QCOMPARE(l.mapping_uid, std::string("map-test-1"));
        QCOMPARE(cell(b, l.replay_uid, EpisodeTableModel::kLink),
                 QStringLiteral("\u2190 ") + QString::fromUtf8(human));
      }
    }
    QCOMPARE(linked, std::size_t(2));
    QCOMPARE(b.shownUids().size(), std::size_t(6));
  }

  void finishesAndReportsFailures() {
    EpisodeBrowser& b = *browser_;
    b.selectUids({"ep-h2"});
    b.action(BrowserAction::Replay)->trigger();
    launcher_->step();
    QVERIFY(!b.replayRunning());
    QVERIFY2(b.messageText().contains(QStringLiteral("finished: 1 of 1")),
             qPrintable(b.messageText()));
    QCOMPARE(cell(b, "ep-h2", EpisodeTableModel::kLink), QStringLiteral("\u2192 1 replay"));

    b.selectUids({"ep-h1", "ep-h3"});
    b.action(BrowserAction::Replay)->trigger();
    launcher_->fail("robot hand: watchdog fired (no command for 120 ms)");
    QCOMPARE(b.messageLevel(), MessageLevel::Error);
    QVERIFY(b.messageText().contains(QStringLiteral("watchdog fired")));
    QVERIFY(!child<QProgressBar>(b, "replay_progress")->isVisible());
  }

  void refusesWhatCannotBeReplayed() {
    EpisodeBrowser& b = *browser_;
    // Only babbling selected: the action is off, and triggering it anyway says why.
    b.selectUids({"ep-b1"});
    QVERIFY(!b.action(BrowserAction::Replay)->isEnabled());
    b.replaySelected();
    QCOMPARE(b.messageLevel(), MessageLevel::Error);
    QVERIFY(b.messageText().contains(QStringLiteral("human demos")));
    QCOMPARE(launcher_->starts(), 0);

    b.selectUids({"ep-h1"});
    answer_ = false;  // the user says no: the robot does not move
    b.replaySelected();
    QCOMPARE(questions_.size(), 1);
    QCOMPARE(launcher_->starts(), 0);
    answer_ = true;

    launcher_->set_mapping("");
    b.replaySelected();
    QVERIFY(b.messageText().contains(QStringLiteral("No active mapping")));
    QCOMPARE(launcher_->starts(), 0);

    browser_->setReplayLauncher(nullptr);
    b.replaySelected();
    QVERIFY(b.messageText().contains(QStringLiteral("not available")));
  }

  void showsWhenTheLauncherRefusesToStart() {
    EpisodeBrowser& b = *browser_;
    // Someone else (the calibration wizard, say) has the robot replaying already.
    bool outside_finished = false;
    launcher_->start(
        {"ep-h1"}, [](const ReplayProgress&) {},
        [&](const ReplayOutcome&) { outside_finished = true; });
    b.selectUids({"ep-h2"});
    b.replaySelected();
    QCOMPARE(b.messageLevel(), MessageLevel::Error);
    QVERIFY2(b.messageText().contains(
                 QStringLiteral("did not start: a paired replay is already running")),
             qPrintable(b.messageText()));
    QVERIFY(!b.replayRunning());
    QVERIFY(!child<QProgressBar>(b, "replay_progress")->isVisible());
    launcher_->step();
    QVERIFY(outside_finished);
    QCOMPARE(launcher_->starts(), 1);
  }

 private:
  std::unique_ptr<BrowserTestCatalog> data_;
  std::unique_ptr<FakeReplayLauncher> launcher_;
  std::unique_ptr<EpisodeBrowser> browser_;
  QStringList questions_;
  bool answer_ = true;
};

QTEST_MAIN(TstEpisodeReplay)
#include "tst_episode_replay.moc"
