// TraceView fed from a fake source: what it draws, how focus works, the
// overlaid and side-by-side arrangements, and showing a subset of joints
// (directly and through TraceViewToolbar).
#include <cmath>
#include <random>
#include <stdexcept>

#include <QAction>
#include <QSignalSpy>
#include <QToolButton>
#include <QtTest>

#include "tests/widgets/widget_test_util.hpp"
#include "widgets/trace_colors.hpp"
#include "widgets/trace_view.hpp"
#include "widgets/trace_view_toolbar.hpp"

using namespace seedumi;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kNow = 20'000 * kMs;

std::vector<TraceChannel> hand_like_channels() {
  std::vector<TraceChannel> channels;
  for (int i = 0; i < 20; ++i) channels.push_back({QStringLiteral("joint_%1").arg(i), -1.0, 1.5});
  return channels;
}

// 1 kHz rows for the 10 s before kNow: the robot side falls short of the human one.
class FakeTraceSource final : public TraceSource {
 public:
  enum class Shape { Waves = 0, FlatWithSpike, Flat, Nothing };
  explicit FakeTraceSource(Shape shape) : shape_(shape) {}
  std::int64_t now_ns() const override { return now_; }
  TraceSamples samples_since(TraceSide side, std::int64_t since_ns) const override {
    requests.push_back(since_ns);
    TraceSamples out;
    out.width = 20;
    if (shape_ == Shape::Nothing) return out;
    // On a whole-millisecond grid, whatever the clock: the same rows for every request.
    const std::int64_t oldest = (now_ - 10'000 * kMs + kMs - 1) / kMs * kMs;
    for (std::int64_t t = oldest; t < now_; t += kMs) {
      if (t < since_ns || (t >= gap_begin_ns && t < gap_end_ns)) continue;
      out.t_ns.push_back(t);
      const double t_s = double(t) * 1e-9;
      for (int c = 0; c < 20; ++c) {
        double v = 0.0;
        if (shape_ == Shape::Waves) {
          v = 0.6 + 0.5 * std::sin(2.0 * M_PI * t_s / 4.0 + c);
          if (side == TraceSide::Robot) v *= 0.7;
        } else if (shape_ == Shape::FlatWithSpike && side == TraceSide::Human && c == 0 &&
                   t == now_ - 5'000 * kMs) {
          v = 1.45;
        }
        out.values.push_back(float(v));
      }
    }
    return out;
  }
  std::int64_t now_ = kNow;
  // No rows in [gap_begin_ns, gap_end_ns): a sensor that dropped out.
  std::int64_t gap_begin_ns = 0;
  std::int64_t gap_end_ns = 0;
  mutable std::vector<std::int64_t> requests;

 private:
  Shape shape_;
};

}  // namespace

class TstTraceView : public QObject {
  Q_OBJECT
 private slots:
  void drawsBothTracesInEveryMultiple() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.resize(900, 640);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setSource(&source);
    const QImage image = view.grab().toImage();
    QVERIFY(test::colour_variety(image) > 20);
    for (int c = 0; c < 20; ++c) {
      const QRect cell = view.cellRect(c);
      QVERIFY2(test::count_near(image, cell, trace_colors::human()) > 30,
               qPrintable(QString::number(c)));
      QVERIFY2(test::count_near(image, cell, trace_colors::robot()) > 30,
               qPrintable(QString::number(c)));
    }
    // The discrepancy of channel 0 is the last human value minus the last robot value.
    const double t_s = double(kNow - kMs) * 1e-9;
    const double human = 0.6 + 0.5 * std::sin(2.0 * M_PI * t_s / 4.0);
    QCOMPARE_LE(std::abs(view.latestDiscrepancyRad(0) - 0.3 * human), 1e-5);
  }

  void emptySourceSaysNoData() {
    FakeTraceSource source(FakeTraceSource::Shape::Nothing);
    TraceView view(hand_like_channels(), 4);
    view.resize(600, 500);
    view.setSource(&source);
    const QImage image = view.grab().toImage();
    for (int c = 0; c < 20; ++c) {
      QCOMPARE(test::count_near(image, view.cellRect(c), trace_colors::robot(), 10), 0);
      QCOMPARE(test::count_near(image, view.cellRect(c), trace_colors::human(), 10), 0);
    }
    QCOMPARE(view.latestDiscrepancyRad(3), 0.0);
  }

  void aOneSampleSpikeReachesTheTopOfItsPlot() {
    // A 1 ms spike in 10 s at ~200 px: an averaging view would flatten it to nothing.
    const auto top_blue = [](FakeTraceSource::Shape shape) {
      FakeTraceSource source(shape);
      TraceView view(hand_like_channels(), 4);
      view.resize(900, 640);
      view.setSource(&source);
      const QImage image = view.grab().toImage();
      const QRect cell = view.cellRect(0);
      const QRect top_band(cell.left(), cell.top() + 20, cell.width(), cell.height() / 5);
      return test::count_near(image, top_band, trace_colors::human(), 40);
    };
    QCOMPARE(top_blue(FakeTraceSource::Shape::Flat), 0);
    QVERIFY(top_blue(FakeTraceSource::Shape::FlatWithSpike) > 0);
  }

  void refreshFetchesOnlyNewRows() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.setSource(&source);
    source.requests.clear();
    source.now_ += 500 * kMs;
    view.refresh();
    QCOMPARE(source.requests.size(), std::size_t(2));  // human and robot
    for (const auto since : source.requests) QCOMPARE(since, kNow - kMs + 1);
  }

  void doubleClickFocusesAndEscReturns() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.resize(900, 640);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setSource(&source);
    QSignalSpy spy(&view, &TraceView::focusChanged);

    QCOMPARE(view.channelAt(view.cellRect(6).center()), 6);
    QTest::mouseDClick(&view, Qt::LeftButton, {}, view.cellRect(6).center());
    QCOMPARE(view.focusedChannel(), 6);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.takeFirst().at(0).toInt(), 6);
    const QImage focused = view.grab().toImage();
    QVERIFY(test::count_near(focused, focused.rect(), trace_colors::human()) > 300);
    QVERIFY(test::count_near(focused, focused.rect(), trace_colors::robot()) > 300);

    QTest::keyClick(&view, Qt::Key_Escape);
    QCOMPARE(view.focusedChannel(), TraceView::kNoFocus);
    QCOMPARE(spy.count(), 1);

    view.focusChannel(19);
    auto* back = view.findChild<QToolButton*>();
    QVERIFY(back != nullptr && back->isVisible());
    QTest::mouseClick(back, Qt::LeftButton);
    QCOMPARE(view.focusedChannel(), TraceView::kNoFocus);
    QVERIFY(!back->isVisible());
    view.focusChannel(42);  // out of range: stays on the grid
    QCOMPARE(view.focusedChannel(), TraceView::kNoFocus);
  }

  void sideBySideDrawsEachSideInItsOwnPlot() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.resize(900, 640);
    view.setSource(&source);
    QSignalSpy spy(&view, &TraceView::arrangementChanged);
    QCOMPARE(view.cellPlotRects(5).size(), std::size_t(1));
    view.setArrangement(TraceArrangement::SideBySide);
    QCOMPARE(spy.count(), 1);
    const QImage image = view.grab().toImage();
    for (int c = 0; c < 20; ++c) {
      const auto plots = view.cellPlotRects(c);
      QCOMPARE(plots.size(), std::size_t(2));
      QVERIFY(plots[0].right() < plots[1].left());
      QCOMPARE(plots[0].size(), plots[1].size());
      const QString where = QString::number(c);
      QVERIFY2(test::count_near(image, plots[0], trace_colors::human(), 10) > 30,
               qPrintable(where));
      QVERIFY2(test::count_near(image, plots[0], trace_colors::robot(), 10) == 0,
               qPrintable(where));
      QVERIFY2(test::count_near(image, plots[1], trace_colors::robot(), 10) > 30,
               qPrintable(where));
      QVERIFY2(test::count_near(image, plots[1], trace_colors::human(), 10) == 0,
               qPrintable(where));
    }
    // The focused joint too: human plot left, robot plot right.
    view.focusChannel(3);
    const QImage focused = view.grab().toImage();
    // Below the legend; the two plots meet near the middle, with a gap for the time labels.
    const QRect left(0, 30, view.width() / 2 - 20, view.height() - 30);
    const QRect right(view.width() / 2 + 20, 30, view.width() / 2 - 20, view.height() - 30);
    QVERIFY(test::count_near(focused, left, trace_colors::human(), 10) > 300);
    QVERIFY(test::count_near(focused, left, trace_colors::robot(), 10) == 0);
    QVERIFY(test::count_near(focused, right, trace_colors::robot(), 10) > 300);
    QVERIFY(test::count_near(focused, right, trace_colors::human(), 10) == 0);
    view.setArrangement(TraceArrangement::Overlaid);
    QCOMPARE(view.cellPlotRects(3).size(), std::size_t(1));
  }

  void hiddenJointsLeaveTheGridAndTheRestGrow() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.resize(900, 640);
    view.setSource(&source);
    const QRect full_cell = view.cellRect(0);
    QSignalSpy spy(&view, &TraceView::visibleChannelsChanged);
    // Hide rows 1..4 except channel 4 (row 1, column 0) and column 3 of row 0.
    std::vector<bool> visible(20, false);
    visible[0] = visible[1] = visible[2] = visible[4] = true;
    view.setVisibleChannels(visible);
    QCOMPARE(spy.count(), 1);
    QCOMPARE(view.visibleChannelCount(), 4);
    QVERIFY(view.cellRect(3).isEmpty());
    QVERIFY(view.cellRect(19).isEmpty());
    QCOMPARE(view.channelAt(view.cellRect(4).center()), 4);
    // Two rows and three columns remain: the cells grew, and joint columns stay aligned.
    QVERIFY(view.cellRect(0).width() > full_cell.width());
    QVERIFY(view.cellRect(0).height() > 2 * full_cell.height());
    QCOMPARE(view.cellRect(4).left(), view.cellRect(0).left());
    QVERIFY(view.cellRect(4).top() > view.cellRect(0).bottom() - 1);
    const QImage image = view.grab().toImage();
    QVERIFY(test::count_near(image, view.cellRect(4), trace_colors::human()) > 30);
    // Hiding the focused joint returns to the grid.
    view.focusChannel(4);
    QCOMPARE(view.focusedChannel(), 4);
    view.setChannelVisible(4, false);
    QCOMPARE(view.focusedChannel(), TraceView::kNoFocus);
    view.focusChannel(4);  // hidden: cannot be focused
    QCOMPARE(view.focusedChannel(), TraceView::kNoFocus);
    // Nothing shown: no trace pixel anywhere, and a hint instead.
    view.setVisibleChannels(std::vector<bool>(20, false));
    const QImage empty = view.grab().toImage();
    QCOMPARE(test::count_near(empty, empty.rect().adjusted(0, 30, 0, 0), trace_colors::human(), 10),
             0);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             view.setVisibleChannels(std::vector<bool>(3, true)));
  }

  void toolbarPicksFingersJointsAndArrangement() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.setSource(&source);
    const QStringList fingers = {"thumb", "index", "middle", "ring", "little"};
    TraceViewToolbar toolbar(view, fingers);
    QCOMPARE(toolbar.groupCount(), 5);
    QCOMPARE(toolbar.groupAction(2)->text(), QStringLiteral("middle"));
    QVERIFY(toolbar.arrangementAction(TraceArrangement::Overlaid)->isChecked());

    toolbar.groupAction(1)->trigger();  // hide the index finger
    QCOMPARE(view.visibleChannelCount(), 16);
    for (int c = 4; c < 8; ++c) QVERIFY(!view.channelVisible(c));
    QVERIFY(!toolbar.groupAction(1)->isChecked());
    QVERIFY(!toolbar.jointAction(5)->isChecked());
    QVERIFY(toolbar.jointsButton()->text().contains(QStringLiteral("16 of 20")));

    toolbar.jointAction(6)->trigger();  // one index joint back
    QVERIFY(view.channelVisible(6));
    QVERIFY(toolbar.groupAction(1)->isChecked());  // the finger is partly shown
    toolbar.jointAction(0)->trigger();             // hide one thumb joint
    QVERIFY(!view.channelVisible(0));

    toolbar.arrangementAction(TraceArrangement::SideBySide)->trigger();
    QCOMPARE(view.arrangement(), TraceArrangement::SideBySide);
    view.setArrangement(TraceArrangement::Overlaid);  // from elsewhere: the toolbar follows
    QVERIFY(toolbar.arrangementAction(TraceArrangement::Overlaid)->isChecked());

    // What the main window saves and restores.
    const QStringList hidden = hiddenChannelNames(view);
    QCOMPARE(hidden, QStringList({"joint_0", "joint_4", "joint_5", "joint_7"}));
    TraceView other(hand_like_channels(), 4);
    showAllBut(other, hidden + QStringList{"no_such_joint"});
    QCOMPARE(other.visibleChannels(), view.visibleChannels());
    QCOMPARE(arrangementFromName(arrangementName(TraceArrangement::SideBySide)),
             TraceArrangement::SideBySide);
    QCOMPARE(arrangementFromName(QStringLiteral("garbage")), TraceArrangement::Overlaid);
  }

  void framesAfterFramesDrawWhatOneFreshFrameDraws() {
    // The grid keeps its columns between frames and folds in only new rows; after
    // many uneven refreshes, a gap in the data and a resize, it must draw exactly
    // what a view that decimated everything at once draws.
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    source.gap_begin_ns = kNow + 9'000 * kMs;
    source.gap_end_ns = kNow + 9'400 * kMs;
    TraceView live(hand_like_channels(), 4);
    live.resize(820, 520);
    live.setSource(&source);
    std::mt19937 rng(5);
    for (int frame = 0; frame < 400; ++frame) {
      // Uneven frame times, ~14 s in all: the buffer is compacted on the way.
      source.now_ += 1 + std::int64_t(rng() % 70) * kMs;
      live.refresh();
      if (frame == 250) live.resize(700, 480);                // other columns: recomputed once
      if (frame % 40 == 0 || frame > 250) (void)live.grab();  // painted, so folded in
    }
    TraceView fresh(hand_like_channels(), 4);
    fresh.resize(700, 480);
    fresh.setSource(&source);
    const QImage a = live.grab().toImage();
    const QImage b = fresh.grab().toImage();
    QCOMPARE(a.size(), b.size());
    QVERIFY(a == b);
    // And the picture is not trivially equal: both sides are drawn.
    QVERIFY(test::count_near(a, live.cellRect(5), trace_colors::human(), 10) > 50);
    QVERIFY(test::count_near(a, live.cellRect(5), trace_colors::robot(), 10) > 50);
  }

  // Cost of one repaint of 20 multiples, 2 x 10,000 rows each. Prints a figure,
  // never fails on it: run `widgets_tst_trace_view benchmarkGridRepaint` to read it.
  void benchmarkGridRepaint() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    TraceView view(hand_like_channels(), 4);
    view.resize(820, 520);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setSource(&source);
    QBENCHMARK {
      view.repaint();
    }
  }

  void benchmarkDecimateAllChannels() {
    FakeTraceSource source(FakeTraceSource::Shape::Waves);
    const TraceSamples s = source.samples_since(TraceSide::Human, 0);
    QBENCHMARK {
      const auto columns =
          decimate_min_max_all(s.t_ns, s.values, s.width, kNow - 10'000 * kMs, kNow, 200);
      QCOMPARE(columns.size(), std::size_t(20 * 200));
    }
  }
};

QTEST_MAIN(TstTraceView)
#include "tst_trace_view.moc"
