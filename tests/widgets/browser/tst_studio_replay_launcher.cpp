// The studio's real paired-replay launcher: real human episodes on disk, a tiny learned mapping
// under <data>/mappings/, the sim robot on a worker thread. Every callback arrives on the GUI
// thread; Cancel bins the partial replay; bad requests are refused before anything runs; the
// browser shows the new replays linked to their sources.
#include <memory>

#include <QThread>
#include <QToolButton>
#include <QtTest>

#include "app/studio/catalog_episode_backend.hpp"
#include "app/studio/replay_launcher.hpp"
#include "core/errors.hpp"
#include "tests/app/pipelines/calibration/paired_replay_test_data.hpp"
#include "tests/core/temp_dir.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/browser/episode_table_model.hpp"

using namespace seedumi;

class TstStudioReplayLauncher : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    dir_ = std::make_unique<test::TempDir>("studio-replay");
    root_ = std::make_unique<DataRoot>(dir_->path() / "data");
    root_->ensure_writable();
    catalog_ = std::make_unique<Catalog>(root_->catalog_path());
    humans_.clear();
    for (std::uint32_t i = 1; i <= 2; ++i)
      humans_.push_back(test::record_human_episode(*root_, *catalog_, {}, i));
    launcher_ =
        std::make_unique<studio::StudioReplayLauncher>(*root_, *catalog_, "sim", std::nullopt);
    progress_.clear();
    outcomes_.clear();
    wrong_thread_ = 0;
  }
  void cleanup() {
    launcher_.reset();
    catalog_.reset();
    root_.reset();
    dir_.reset();
  }

  void refusesWithoutMappingOrWithBadUids() {
    QCOMPARE(launcher_->active_mapping(), std::string());
    QVERIFY_THROWS_EXCEPTION(ConfigError, start({humans_[0]}));
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-tiny", kDefaultReplayHistoryK);
    QCOMPARE(launcher_->active_mapping(), std::string("f0-tiny"));
    QVERIFY_THROWS_EXCEPTION(ConfigError, start({"ep-unknown"}));
    QVERIFY(!launcher_->running());
    // A model for another K is refused at start, not on the worker.
    std::filesystem::remove_all(root_->path() / "mappings" / "f0-tiny");
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-k2", 2);
    QVERIFY_THROWS_EXCEPTION(ConfigError, start({humans_[0]}));
    QTest::qWait(50);
    QVERIFY(progress_.empty() && outcomes_.empty());
    QCOMPARE(catalog_->count_episodes(), std::size_t(2));
  }

  void replaysOnAWorkerAndReportsOnTheGuiThread() {
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-tiny", kDefaultReplayHistoryK);
    start(humans_);
    QVERIFY(launcher_->running());
    QVERIFY_THROWS_EXCEPTION(ConfigError, start(humans_));  // one batch at a time
    QTRY_COMPARE_WITH_TIMEOUT(outcomes_.size(), std::size_t(1), 60000);
    QVERIFY(!launcher_->running());
    QCOMPARE(wrong_thread_, 0);
    const ReplayOutcome& o = outcomes_[0];
    QCOMPARE(int(o.result), int(ReplayResult::Finished));
    QVERIFY2(o.error.empty(), o.error.c_str());
    QCOMPARE(o.replay_uids.size(), std::size_t(2));
    QVERIFY(!progress_.empty());
    QCOMPARE(progress_.back().episodes_done, std::size_t(2));
    QCOMPARE(progress_.back().fraction, 1.0);
    for (std::size_t i = 0; i < 2; ++i) {
      const auto link = catalog_->source_of(o.replay_uids[i]);
      QVERIFY(link);
      QCOMPARE(link->human_uid, humans_[i]);
      QCOMPARE(link->mapping_uid, std::string("f0-tiny"));
      QCOMPARE(int(catalog_->get_episode(o.replay_uids[i])->status), int(EpisodeStatus::Complete));
    }
  }

  void cancelBinsThePartialReplay() {
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-tiny", kDefaultReplayHistoryK);
    start(humans_);
    QTRY_VERIFY_WITH_TIMEOUT(!progress_.empty() && progress_.back().fraction > 0.05, 60000);
    launcher_->cancel();
    QTRY_COMPARE_WITH_TIMEOUT(outcomes_.size(), std::size_t(1), 60000);
    QCOMPARE(int(outcomes_[0].result), int(ReplayResult::Cancelled));
    QCOMPARE(wrong_thread_, 0);
    QVERIFY(catalog_->episodes_in_status(EpisodeStatus::Recording).empty());
    // The replay in progress ended as recovered and went to the bin, still linked.
    std::size_t binned = 0;
    for (const EpisodeRecord& e : catalog_->bin_contents()) {
      QCOMPARE(int(e.kind), int(EpisodeKind::RobotReplay));
      QVERIFY(catalog_->source_of(e.uid));
      QVERIFY2(e.notes.find("cancelled") != std::string::npos, e.notes.c_str());
      ++binned;
    }
    QCOMPARE(binned, std::size_t(1));
    EpisodeFilter replays;
    replays.kind = EpisodeKind::RobotReplay;  // the bin is left out
    QCOMPARE(catalog_->count_episodes(replays), outcomes_[0].replay_uids.size());
  }

  void destroyingTheLauncherMidBatchLeavesNoRecordingRow() {
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-tiny", kDefaultReplayHistoryK);
    start(humans_);
    QTRY_VERIFY_WITH_TIMEOUT(!progress_.empty(), 60000);
    launcher_.reset();  // cancels and joins
    QCoreApplication::processEvents();
    QVERIFY(outcomes_.empty());  // callbacks to a destroyed launcher are dropped
    QVERIFY(catalog_->episodes_in_status(EpisodeStatus::Recording).empty());
  }

  void theBrowserShowsTheReplaysLinked() {
    test::write_tiny_artifact(root_->path() / "mappings" / "f0-tiny", kDefaultReplayHistoryK);
    CatalogEpisodeBackend backend(*catalog_);
    EpisodeBrowser browser(backend);
    browser.setRefreshIntervalMs(0);
    browser.setReplayLauncher(launcher_.get());
    browser.setConfirmation([](const QString&) { return true; });
    browser.resize(1100, 500);
    browser.show();
    QVERIFY(QTest::qWaitForWindowExposed(&browser));
    browser.selectUids({humans_[1]});
    browser.action(BrowserAction::Replay)->trigger();
    QVERIFY(browser.replayRunning());
    QTRY_VERIFY_WITH_TIMEOUT(!browser.replayRunning(), 60000);
    QVERIFY2(browser.messageText().contains(QStringLiteral("finished: 1 of 1")),
             qPrintable(browser.messageText()));
    const auto replays = catalog_->replays_of(humans_[1]);
    QCOMPARE(replays.size(), std::size_t(1));
    const auto row = browser.model()->rowOf(replays[0].replay_uid);
    QVERIFY(row);
    QCOMPARE(browser.model()->index(*row, EpisodeTableModel::kLink).data().toString(),
             QStringLiteral("\u2190 ") + QString::fromStdString(humans_[1]));
    if (qEnvironmentVariableIsSet("SEEDUMI_REPLAY_SCREENSHOT")) {
      browser.selectUids({humans_[1], replays[0].replay_uid});
      QCoreApplication::processEvents();
      browser.grab().save(qEnvironmentVariable("SEEDUMI_REPLAY_SCREENSHOT"));
    }
  }

 private:
  void start(const std::vector<std::string>& uids) {
    launcher_->start(
        uids,
        [this](const ReplayProgress& p) {
          if (QThread::currentThread() != qApp->thread()) ++wrong_thread_;
          progress_.push_back(p);
        },
        [this](const ReplayOutcome& o) {
          if (QThread::currentThread() != qApp->thread()) ++wrong_thread_;
          outcomes_.push_back(o);
        });
  }

  std::unique_ptr<test::TempDir> dir_;
  std::unique_ptr<DataRoot> root_;
  std::unique_ptr<Catalog> catalog_;
  std::unique_ptr<studio::StudioReplayLauncher> launcher_;
  std::vector<std::string> humans_;
  std::vector<ReplayProgress> progress_;
  std::vector<ReplayOutcome> outcomes_;
  int wrong_thread_ = 0;
};

QTEST_MAIN(TstStudioReplayLauncher)
#include "tst_studio_replay_launcher.moc"
