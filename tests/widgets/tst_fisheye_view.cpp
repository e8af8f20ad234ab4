// FisheyeView: BGR24 wrapping, aspect-kept scaling, the overlay's words, and
// undistortion checked against a KB4 projection computed here by hand.
#include <cmath>
#include <stdexcept>

#include <QToolButton>
#include <QtTest>

#include "tests/widgets/widget_test_util.hpp"
#include "widgets/fisheye_view.hpp"

using namespace seedumi;

namespace {

std::shared_ptr<const std::vector<std::uint8_t>> solid_bgr(int w, int h, std::uint8_t b,
                                                           std::uint8_t g, std::uint8_t r) {
  auto pixels = std::make_shared<std::vector<std::uint8_t>>(std::size_t(w) * h * 3);
  for (std::size_t i = 0; i < pixels->size(); i += 3) {
    (*pixels)[i] = b;
    (*pixels)[i + 1] = g;
    (*pixels)[i + 2] = r;
  }
  return pixels;
}

// The simulated camera's lens (drivers/sim_camera/fisheye_layout.cpp).
FisheyeLens sim_lens() {
  return FisheyeLens{800,  800, 308.0, 308.0, 399.5, 399.5, {-0.00918, 0.04838, -0.04577, 0.00896},
                     150.0};
}

// Where the ray (x, y, 1) lands in the fisheye image (Kannala-Brandt, as cv::fisheye).
QPointF kb4_pixel(const FisheyeLens& lens, double x, double y) {
  const double r = std::hypot(x, y);
  const double theta = std::atan(r);
  const double t2 = theta * theta;
  const double theta_d =
      theta * (1 + t2 * (lens.k[0] + t2 * (lens.k[1] + t2 * (lens.k[2] + t2 * lens.k[3]))));
  return {lens.cx + lens.fx * theta_d * x / r, lens.cy + lens.fy * theta_d * y / r};
}

// A black 800x800 frame with a white disc (radius 6 px) centred on `at`.
std::shared_ptr<const std::vector<std::uint8_t>> frame_with_disc(QPointF at) {
  auto pixels = std::make_shared<std::vector<std::uint8_t>>(800 * 800 * 3, 0);
  for (int y = 0; y < 800; ++y) {
    for (int x = 0; x < 800; ++x) {
      if (std::hypot(x - at.x(), y - at.y()) <= 6.0) {
        std::fill_n(pixels->begin() + (y * 800 + x) * 3, 3, std::uint8_t(255));
      }
    }
  }
  return pixels;
}

// Centroid of the bright pixels of `image` (-1, -1 when none).
QPointF bright_centroid(const QImage& image) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const double w = qGray(image.pixel(x, y)) / 255.0;
      if (w < 0.2) continue;
      sx += w * x;
      sy += w * y;
      n += w;
    }
  }
  return n > 0 ? QPointF(sx / n, sy / n) : QPointF(-1, -1);
}

}  // namespace

class TstFisheyeView : public QObject {
  Q_OBJECT
 private slots:
  void wrapsBgrPixelsInTheRightOrder() {
    const QImage image = FisheyeView::imageFromBgr24(solid_bgr(8, 4, 10, 20, 230), 8, 4);
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), QSize(8, 4));
    const QColor c = image.pixelColor(3, 2);
    QCOMPARE(c.red(), 230);
    QCOMPARE(c.green(), 20);
    QCOMPARE(c.blue(), 10);
  }

  void imageOutlivesTheCallersPointer() {
    QImage image;
    {
      auto pixels = solid_bgr(4, 4, 1, 2, 3);
      image = FisheyeView::imageFromBgr24(pixels, 4, 4);
    }
    QCOMPARE(image.pixelColor(0, 0).red(), 3);
  }

  void refusesBuffersTooSmallOrMissing() {
    QVERIFY(FisheyeView::imageFromBgr24(solid_bgr(4, 4, 0, 0, 0), 4, 5).isNull());
    QVERIFY(FisheyeView::imageFromBgr24(nullptr, 4, 4).isNull());
    QVERIFY(FisheyeView::imageFromBgr24(solid_bgr(4, 4, 0, 0, 0), 0, 4).isNull());
  }

  void keepsTheAspectAndShowsTheFrame() {
    FisheyeView view;
    view.resize(400, 200);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(!view.hasFrame());
    FrameStats stats;
    stats.measured_fps = 29.7;
    stats.nominal_fps = 30.0;
    stats.frames_received = 1234;
    stats.frames_dropped = 3;
    stats.frame_age_ns = 20'000'000;
    view.setFrame(FisheyeView::imageFromBgr24(solid_bgr(800, 800, 40, 200, 30), 800, 800), stats);
    QCOMPARE(view.imageRect(), QRect(100, 0, 200, 200));
    const QImage shot = view.grab().toImage();
    // Green frame in the middle, dark bars at the sides.
    QVERIFY(test::near_colour(shot.pixel(200, 150), QColor(30, 200, 40), 4));
    QVERIFY(test::near_colour(shot.pixel(50, 150), QColor(0x20, 0x20, 0x20), 4));
    QVERIFY(test::colour_variety(shot) > 4);  // the overlay text is there too
    const QStringList lines = view.overlayLines();
    QCOMPARE(lines.size(), 2);
    QVERIFY(lines[0].contains(QStringLiteral("29.7 fps")));
    QVERIFY(lines[0].contains(QStringLiteral("30")));
    QVERIFY(lines[1].contains(QStringLiteral("1234 frames")));
    QVERIFY(lines[1].contains(QStringLiteral("3 dropped")));
  }

  void saysWhenTheCameraWentQuiet() {
    FisheyeView view;
    FrameStats stats;
    stats.frame_age_ns = 2'340'000'000;
    view.setStats(stats);
    const QStringList lines = view.overlayLines();
    QCOMPARE(lines.size(), 3);
    QCOMPARE(lines[2], QStringLiteral("no data for 2.3 s"));
  }

  void undistortsWithTheLensIntrinsics() {
    // A point 40 degrees off axis, to the right and 10 degrees down: the fisheye
    // pulls it towards the centre, the perspective view puts it at f * tan.
    const FisheyeLens lens = sim_lens();
    const double x = std::tan(40.0 * M_PI / 180.0);
    const double y = std::tan(10.0 * M_PI / 180.0);
    FisheyeView view;
    view.resize(400, 400);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setLens(lens);
    view.setFrame(FisheyeView::imageFromBgr24(frame_with_disc(kb4_pixel(lens, x, y)), 800, 800),
                  FrameStats{});
    QCOMPARE(view.imageRect(), QRect(0, 0, 400, 400));

    view.grab();
    const QPointF raw = bright_centroid(view.shownImage());
    const QPointF fisheye = kb4_pixel(lens, x, y);
    QVERIFY2(std::abs(raw.x() - ((fisheye.x() + 0.5) / 2 - 0.5)) < 1.0,
             qPrintable(QString::number(raw.x())));

    auto* button = view.undistortButton();
    QVERIFY(button->isEnabled());
    QTest::mouseClick(button, Qt::LeftButton);
    QCOMPARE(view.display(), FisheyeDisplay::Undistorted);
    view.grab();
    const QImage shown = view.shownImage();
    QCOMPARE(shown.size(), QSize(400, 400));
    const double f = 200.0 / std::tan(0.5 * FisheyeView::kUndistortedFovDeg * M_PI / 180.0);
    const QPointF expected(199.5 + f * x, 199.5 + f * y);
    const QPointF got = bright_centroid(shown);
    QVERIFY2(std::hypot(got.x() - expected.x(), got.y() - expected.y()) < 1.5,
             qPrintable(QStringLiteral("disc at %1,%2, expected %3,%4")
                            .arg(got.x())
                            .arg(got.y())
                            .arg(expected.x())
                            .arg(expected.y())));
    // Not where the raw picture has it: the view really changed its mapping.
    QVERIFY(std::abs(got.x() - raw.x()) > 5);
    QVERIFY(view.overlayLines().last().contains(QStringLiteral("undistorted")));

    QTest::mouseClick(button, Qt::LeftButton);
    QCOMPARE(view.display(), FisheyeDisplay::Raw);
    view.grab();
    QVERIFY(std::abs(bright_centroid(view.shownImage()).x() - raw.x()) < 0.5);
  }

  void withoutALensThereIsNothingToUndistort() {
    FisheyeView view;
    QVERIFY(!view.canUndistort());
    QVERIFY(!view.undistortButton()->isEnabled());
    view.setDisplay(FisheyeDisplay::Undistorted);
    QCOMPARE(view.display(), FisheyeDisplay::Raw);
    view.setLens(sim_lens());
    view.setDisplay(FisheyeDisplay::Undistorted);
    QCOMPARE(view.display(), FisheyeDisplay::Undistorted);
    view.setLens(std::nullopt);  // a camera without intrinsics replaced it
    QCOMPARE(view.display(), FisheyeDisplay::Raw);
  }

  void refusesALensItCannotUse() {
    FisheyeView view;
    FisheyeLens bad = sim_lens();
    bad.fx = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, view.setLens(bad));
    bad = sim_lens();
    bad.width = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, view.setLens(bad));
    bad = sim_lens();
    bad.k[2] = std::nan("");
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, view.setLens(bad));
    QVERIFY(!view.canUndistort());
  }
};

QTEST_MAIN(TstFisheyeView)
#include "tst_fisheye_view.moc"
