// The review panel on real recorded episodes (offscreen): open, scrub, seek to
// the right frame, I/O trims on the undo stack checked in the catalog after
// every step, keys that win over the studio's application-wide Space, markers,
// playback, and a replay overlaid with its discrepancy.
#include <QComboBox>
#include <QShortcut>
#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>

#include "core/errors.hpp"
#include "core/review/review_catalog.hpp"
#include "tests/core/review_test_episode.hpp"
#include "tests/core/temp_dir.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/review/discrepancy_plot.hpp"
#include "widgets/review/review_panel.hpp"
#include "widgets/review/review_timeline.hpp"
#include "widgets/trace_view.hpp"

using namespace seedumi;

namespace {
constexpr std::int64_t kMs = 1'000'000;

// The real catalog, except that it can be told to refuse marker writes (a
// locked or vanished catalog) to check that the panel then shows and undoes
// nothing it did not store.
class RefusingCatalog final : public ReviewCatalog {
 public:
  explicit RefusingCatalog(ReviewCatalog& real) : real_(real) {}
  bool refuse = false;
  std::filesystem::path episode_folder(const std::string& uid) const override {
    return real_.episode_folder(uid);
  }
  EpisodeKind kind(const std::string& uid) const override { return real_.kind(uid); }
  TrimSpan trim(const std::string& uid) const override { return real_.trim(uid); }
  void set_trim(const std::string& uid, const TrimSpan& t) override { real_.set_trim(uid, t); }
  std::vector<std::string> replays_of(const std::string& uid) const override {
    return real_.replays_of(uid);
  }
  std::vector<EpisodeMarker> markers(const std::string& uid) const override {
    return real_.markers(uid);
  }
  std::int64_t add_marker(const std::string& uid, TimeNs t_ns, const std::string& label) override {
    if (refuse) throw IoError("catalog is busy (test)");
    return real_.add_marker(uid, t_ns, label);
  }
  void remove_marker(const std::string& uid, std::int64_t id) override {
    if (refuse) throw IoError("catalog is busy (test)");
    real_.remove_marker(uid, id);
  }
  std::vector<ReviewListing> reviewable_episodes() const override {
    return real_.reviewable_episodes();
  }

 private:
  ReviewCatalog& real_;
};
}  // namespace

class TstReviewPanel : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("seedumi-review-panel");
    // Stopped at the last sample: the catalog's length is the episode's, so
    // markers anywhere on the timeline fit it.
    root_ = std::make_unique<test::ReviewDataRoot>(dir_->path(), 64, test::StopTime::AtLastSample);
    human_ = root_->record(3.0, EpisodeKind::HumanDemo, {1000 * kMs});
    replay_ = root_->record(3.0, EpisodeKind::RobotReplay);
    root_->catalog().link_replay(human_, replay_, "");
    catalog_ = std::make_unique<CatalogReview>(root_->catalog(), root_->path());
  }

  void opensAndScrubs() {
    ReviewPanel panel(catalog_.get());
    panel.resize(1200, 760);
    panel.show();
    QSignalSpy moved(&panel, &ReviewPanel::playheadChanged);
    QVERIFY2(panel.openEpisode(QString::fromStdString(human_)), qPrintable(panel.message()));
    QCOMPARE(panel.episodeUid(), QString::fromStdString(human_));
    QVERIFY(panel.frameView()->hasFrame());
    // Click at the middle of the timeline: the playhead goes there.
    ReviewTimeline* tl = panel.timeline();
    const std::int64_t mid = panel.episode()->duration_ns() / 2;
    QTest::mouseClick(tl, Qt::LeftButton, {},
                      QPoint(tl->xForTime(mid), tl->trackRect().center().y()));
    QVERIFY(std::llabs(panel.playheadNs() - mid) <= tl->durationNs() / tl->trackRect().width() + 1);
    QVERIFY(!moved.isEmpty());
    QCOMPARE(moved.last().at(0).toLongLong(), panel.playheadNs());
    // Drag to near the end.
    QTest::mousePress(tl, Qt::LeftButton, {}, QPoint(tl->xForTime(mid), 10));
    QTest::mouseMove(tl, QPoint(tl->xForTime(panel.episode()->duration_ns() - 200 * kMs), 10));
    QTest::mouseRelease(tl, Qt::LeftButton, {},
                        QPoint(tl->xForTime(panel.episode()->duration_ns() - 200 * kMs), 10));
    QVERIFY(panel.playheadNs() > mid + 500 * kMs);
    // The pose hook follows the playhead.
    const auto q = panel.jointsAt(ReviewTrack::HumanEncoders, panel.playheadNs());
    QVERIFY(q.has_value());
    QCOMPARE(*q,
             panel.episode()->joints_at(ReviewTrack::HumanEncoders, panel.playheadNs()).value());
    // Unknown uid: a clear message, the open episode stays.
    QVERIFY(!panel.openEpisode(QStringLiteral("ep-not-there")));
    QVERIFY(panel.message().contains(QStringLiteral("ep-not-there")));
    QCOMPARE(panel.episodeUid(), QString::fromStdString(human_));
  }

  void seekShowsTheFrameAtThePlayhead() {
    ReviewPanel panel(catalog_.get());
    panel.resize(1200, 760);
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    const auto& frames = panel.episode()->frames();
    QVERIFY(frames.size() >= 80);
    for (std::size_t i : {std::size_t{50}, std::size_t{7}, std::size_t{31}, std::size_t{30},
                          frames.size() - 1, std::size_t{0}}) {
      // Half-way between frame i and i+1: frame i is the one on screen.
      const std::int64_t t =
          i + 1 < frames.size() ? (frames[i].t_ns + frames[i + 1].t_ns) / 2 : frames[i].t_ns;
      panel.seek(t);
      QCOMPARE(panel.shownFrame().value(), i);
      // The pixels shown are frame i's (flat grey of a known level).
      const QImage shown = panel.frameView()->grab().toImage();
      const QColor c = shown.pixelColor(panel.frameView()->imageRect().center());
      QVERIFY2(std::abs(c.red() - test::frame_level(frames[i].frame_index)) <= 4,
               qPrintable(QStringLiteral("frame %1: red %2, want %3")
                              .arg(i)
                              .arg(c.red())
                              .arg(test::frame_level(frames[i].frame_index))));
    }
    QVERIFY(panel.lastSeekMs() > 0.0);
  }

  void trimUndoRedoIsInTheCatalog() {
    ReviewPanel panel(catalog_.get());
    panel.resize(1200, 760);
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    QApplication::setActiveWindow(&panel);  // Ctrl+Z is a shortcut of the panel's window
    panel.setFocus();
    const auto in_catalog = [&] {
      const auto r = root_->catalog().get_episode(human_);
      return TrimSpan{r->trim_in_ns, r->trim_out_ns};
    };
    QCOMPARE(in_catalog(), TrimSpan{});
    panel.seek(500 * kMs);
    QTest::keyClick(&panel, Qt::Key_I);
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, std::nullopt}));
    panel.seek(2200 * kMs);
    QTest::keyClick(&panel, Qt::Key_O);
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, 2200 * kMs}));
    QCOMPARE(panel.trim(), in_catalog());
    QCOMPARE(panel.episode()->trimmed_span(), (TimeSpan{500 * kMs, 2200 * kMs}));
    // An in point after the out point is refused, with a message; nothing changes.
    panel.seek(2500 * kMs);
    QTest::keyClick(&panel, Qt::Key_I);
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, 2200 * kMs}));
    QVERIFY(panel.message().contains(QStringLiteral("before the out point")));
    QCOMPARE(panel.undoStack()->count(), 2);

    QTest::keyClick(&panel, Qt::Key_Z, Qt::ControlModifier);  // undo the out point
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, std::nullopt}));
    QTest::keyClick(&panel, Qt::Key_Z, Qt::ControlModifier);  // undo the in point
    QCOMPARE(in_catalog(), TrimSpan{});
    QTest::keyClick(&panel, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo in
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, std::nullopt}));
    QTest::keyClick(&panel, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo out
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, 2200 * kMs}));
    panel.clearTrim();
    QCOMPARE(in_catalog(), TrimSpan{});
    panel.undoStack()->undo();
    QCOMPARE(in_catalog(), (TrimSpan{500 * kMs, 2200 * kMs}));

    // A fresh panel reads the trim back from the catalog and starts at the in point.
    ReviewPanel again(catalog_.get());
    QVERIFY(again.openEpisode(QString::fromStdString(human_)));
    QCOMPARE(again.trim(), (TrimSpan{500 * kMs, 2200 * kMs}));
    QCOMPARE(again.playheadNs(), 500 * kMs);
    root_->catalog().set_trim(human_, std::nullopt, std::nullopt);
  }

  void spaceBelongsToTheReviewWhileItHasFocus() {
    QWidget window;
    int session_space = 0;
    // What the session panel does: Space as an application-wide shortcut.
    auto* session = new QShortcut(QKeySequence(Qt::Key_Space), &window);
    session->setContext(Qt::ApplicationShortcut);
    QObject::connect(session, &QShortcut::activated, [&] { ++session_space; });
    auto* panel = new ReviewPanel(catalog_.get(), &window);
    window.resize(1200, 760);
    panel->resize(1200, 760);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(panel->openEpisode(QString::fromStdString(human_)));
    panel->traceView()->setFocus();  // a view inside the panel
    QApplication::setActiveWindow(&window);
    QTest::keyClick(panel->traceView(), Qt::Key_Space);
    QVERIFY(panel->playing());
    QCOMPARE(session_space, 0);
    QTest::keyClick(panel->traceView(), Qt::Key_Space);
    QVERIFY(!panel->playing());
  }

  void playsAtTheChosenSpeedAndStopsAtTheOutPoint() {
    root_->catalog().set_trim(human_, std::nullopt, std::nullopt);
    ReviewPanel panel(catalog_.get());
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    panel.seek(1000 * kMs);
    panel.setOutAtPlayhead();
    panel.seek(200 * kMs);
    panel.setSpeed(4.0);
    panel.play();
    QTRY_VERIFY_WITH_TIMEOUT(!panel.playing(), 3000);  // 0.8 s of episode at 4x: 0.2 s
    QCOMPARE(panel.playheadNs(), 1000 * kMs);
    // Playing again from the out point starts over at the kept span's start.
    panel.setSpeed(0.25);
    panel.play();
    QTest::qWait(400);
    panel.pause();
    QVERIFY(panel.playheadNs() > 0 && panel.playheadNs() < 300 * kMs);
    root_->catalog().set_trim(human_, std::nullopt, std::nullopt);
  }

  void markersAddUndoAndJump() {
    ReviewPanel panel(catalog_.get());
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    panel.setFocus();
    // The recorded mark (1 s into the feed) is there from the start.
    QCOMPARE(panel.markersNs().size(), std::size_t{1});
    const std::int64_t recorded = panel.markersNs()[0];
    panel.seek(2000 * kMs);
    QTest::keyClick(&panel, Qt::Key_M);
    QCOMPARE(panel.markersNs().size(), std::size_t{2});
    panel.seek(0);
    QTest::keyClick(&panel, Qt::Key_BracketRight);
    QCOMPARE(panel.playheadNs(), recorded);
    QTest::keyClick(&panel, Qt::Key_BracketRight);
    QCOMPARE(panel.playheadNs(), 2000 * kMs);
    QTest::keyClick(&panel, Qt::Key_BracketLeft);
    QCOMPARE(panel.playheadNs(), recorded);
    panel.undoStack()->undo();
    QCOMPARE(panel.markersNs().size(), std::size_t{1});
    QCOMPARE(panel.timeline()->markersNs().size(), std::size_t{1});
  }

  void markersAreKeptInTheCatalogWithUndoRedo() {
    RefusingCatalog catalog(*catalog_);
    ReviewPanel panel(&catalog);
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    panel.setFocus();
    const auto stored = [&] {
      std::vector<std::int64_t> t;
      for (const EpisodeMarker& m : root_->catalog().markers_of(human_)) t.push_back(m.t_ns);
      return t;
    };
    const auto shown = [&] {
      std::vector<std::int64_t> t;
      for (const EpisodeMarker& m : panel.catalogMarkers()) t.push_back(m.t_ns);
      return t;
    };
    QVERIFY(stored().empty());
    const std::int64_t recorded = panel.markersNs().at(0);

    // M: written to the catalog at once.
    panel.seek(2000 * kMs);
    QTest::keyClick(&panel, Qt::Key_M);
    panel.seek(500 * kMs);
    QTest::keyClick(&panel, Qt::Key_M);
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs, 2000 * kMs}));
    QCOMPARE(shown(), stored());
    QCOMPARE(panel.markersNs(), (std::vector<std::int64_t>{500 * kMs, recorded, 2000 * kMs}));
    QCOMPARE(panel.timeline()->markersNs(), panel.markersNs());
    QCOMPARE(panel.undoStack()->count(), 2);
    QTest::keyClick(&panel, Qt::Key_M);  // one there already: nothing new
    QCOMPARE(stored().size(), std::size_t{2});
    QCOMPARE(panel.undoStack()->count(), 2);

    // Undo and redo go through the catalog too.
    panel.undoStack()->undo();
    QCOMPARE(stored(), (std::vector<std::int64_t>{2000 * kMs}));
    QCOMPARE(shown(), stored());
    panel.undoStack()->undo();
    QVERIFY(stored().empty());
    QCOMPARE(panel.markersNs(), (std::vector<std::int64_t>{recorded}));
    panel.undoStack()->redo();
    panel.undoStack()->redo();
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs, 2000 * kMs}));
    QCOMPARE(shown(), stored());
    // Each catalog row the panel shows is the catalog's (ids follow the redo).
    const auto rows = root_->catalog().markers_of(human_);
    QCOMPARE(panel.catalogMarkers().at(0).id, rows.at(0).id);
    QCOMPARE(panel.catalogMarkers().at(1).id, rows.at(1).id);

    // Shift+M removes the catalog marker near the playhead; Delete too.
    panel.seek(2000 * kMs + 40 * kMs);
    QTest::keyClick(&panel, Qt::Key_M, Qt::ShiftModifier);
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));
    panel.undoStack()->undo();  // puts it back
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs, 2000 * kMs}));
    panel.undoStack()->redo();
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));
    panel.seek(500 * kMs);
    QTest::keyClick(&panel, Qt::Key_Delete);
    QVERIFY(stored().empty());
    QVERIFY(shown().empty());
    // The recorded mark is not the catalog's: it stays, with a note.
    panel.seek(recorded);
    QTest::keyClick(&panel, Qt::Key_Delete);
    QCOMPARE(panel.markersNs(), (std::vector<std::int64_t>{recorded}));
    QVERIFY(panel.message().contains(QStringLiteral("recorded with the episode")));
    panel.undoStack()->undo();
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));

    // A fresh panel (a later session) loads them from the catalog.
    {
      ReviewPanel again(catalog_.get());
      QVERIFY(again.openEpisode(QString::fromStdString(human_)));
      QCOMPARE(again.markersNs(), (std::vector<std::int64_t>{500 * kMs, recorded}));
      QCOMPARE(again.timeline()->markersNs(), again.markersNs());
    }

    // A catalog that refuses: a message, nothing shown, the undo stack as it
    // was (its redo step, the Delete at 500 ms, kept).
    const int steps = panel.undoStack()->count();
    const int index = panel.undoStack()->index();
    QVERIFY(panel.undoStack()->canRedo());
    catalog.refuse = true;
    panel.seek(1500 * kMs);
    QTest::keyClick(&panel, Qt::Key_M);
    QVERIFY(panel.message().contains(QStringLiteral("Marker not saved")));
    QCOMPARE(panel.markersNs(), (std::vector<std::int64_t>{500 * kMs, recorded}));
    QCOMPARE(panel.undoStack()->count(), steps);
    QCOMPARE(panel.undoStack()->index(), index);
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));
    panel.seek(500 * kMs);
    QTest::keyClick(&panel, Qt::Key_Delete);
    QVERIFY(panel.message().contains(QStringLiteral("Marker not removed")));
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));
    QCOMPARE(panel.markersNs(), (std::vector<std::int64_t>{500 * kMs, recorded}));
    // A redo the catalog refuses drops that step instead of pretending.
    panel.undoStack()->redo();
    QCOMPARE(stored(), (std::vector<std::int64_t>{500 * kMs}));
    QCOMPARE(panel.undoStack()->count(), steps - 1);
    catalog.refuse = false;

    for (const EpisodeMarker& m : root_->catalog().markers_of(human_))
      root_->catalog().remove_marker(human_, m.id);
  }

  void replayIsOverlaidWithItsDiscrepancy() {
    ReviewPanel panel(catalog_.get());
    panel.resize(1200, 760);
    panel.show();
    QVERIFY(panel.openEpisode(QString::fromStdString(human_)));
    QVERIFY(panel.replay() != nullptr);
    QCOMPARE(panel.replay()->uid(), replay_);
    QCOMPARE(panel.replayChooser()->count(), 2);
    QVERIFY(panel.discrepancyPlot()->hasSeries());
    QVERIFY(panel.discrepancyPlot()->caption().contains(QString::fromStdString(replay_)));
    // The robot trace now comes from the replay.
    panel.seek(1500 * kMs);
    QCOMPARE(panel.jointsAt(ReviewTrack::RobotEncoders, 1500 * kMs).value(),
             panel.replay()->joints_at(ReviewTrack::RobotEncoders, 1500 * kMs).value());
    panel.selectRobotSide(0);
    QVERIFY(panel.replay() == nullptr);
    QVERIFY(panel.discrepancyPlot()->caption().contains(QStringLiteral("this episode")));
    // A replay episode itself has no replays: its own robot unit is compared.
    QVERIFY(panel.openEpisode(QString::fromStdString(replay_)));
    QCOMPARE(panel.replayChooser()->count(), 1);
  }

  void cleanupTestCase() {
    catalog_.reset();
    root_.reset();
    dir_.reset();
  }

 private:
  std::unique_ptr<test::TempDir> dir_;
  std::unique_ptr<test::ReviewDataRoot> root_;
  std::unique_ptr<CatalogReview> catalog_;
  std::string human_;
  std::string replay_;
};

QTEST_MAIN(TstReviewPanel)
#include "tst_review_panel.moc"
