#include "widgets/fisheye_view.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <QPainter>
#include <QSignalBlocker>
#include <QToolButton>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "widgets/health_format.hpp"

namespace seedumi {
namespace {

void release_pixels(void* owner) {
  delete static_cast<std::shared_ptr<const std::vector<std::uint8_t>>*>(owner);
}

}  // namespace

FisheyeView::FisheyeView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  undistort_button_ = new QToolButton(this);
  undistort_button_->setText(tr("Undistort"));
  undistort_button_->setCheckable(true);
  connect(undistort_button_, &QToolButton::toggled, this,
          [this](bool on) { setDisplay(on ? FisheyeDisplay::Undistorted : FisheyeDisplay::Raw); });
  setLens(std::nullopt);
}

void FisheyeView::setLens(std::optional<FisheyeLens> lens) {
  if (lens) {
    const auto fail = [](const std::string& what) {
      throw std::invalid_argument("FisheyeView::setLens: " + what);
    };
    if (lens->width <= 0 || lens->height <= 0) {
      fail("image size " + std::to_string(lens->width) + "x" + std::to_string(lens->height) +
           " is not positive");
    }
    if (!(lens->fx > 0) || !(lens->fy > 0) || !std::isfinite(lens->fx) ||
        !std::isfinite(lens->fy)) {
      fail("focal lengths fx, fy must be positive and finite");
    }
    if (!std::isfinite(lens->cx) || !std::isfinite(lens->cy)) fail("principal point is not finite");
    for (const double k : lens->k) {
      if (!std::isfinite(k)) fail("a distortion coefficient k1..k4 is not finite");
    }
  }
  lens_ = lens;
  map_frame_size_ = map_target_size_ = QSize();
  undistort_button_->setEnabled(lens_.has_value());
  undistort_button_->setToolTip(
      lens_ ? tr("Show a %1\u00B0 perspective view of the centre, undistorted with the lens's "
                 "intrinsics")
                  .arg(kUndistortedFovDeg, 0, 'f', 0)
            : tr("This camera reports no lens intrinsics: nothing to undistort with"));
  if (!lens_) setDisplay(FisheyeDisplay::Raw);
  scaled_ = QImage();
  update();
}

void FisheyeView::setDisplay(FisheyeDisplay display) {
  const FisheyeDisplay next = lens_ ? display : FisheyeDisplay::Raw;
  {
    const QSignalBlocker block(undistort_button_);
    undistort_button_->setChecked(next == FisheyeDisplay::Undistorted);
  }
  if (next == display_) return;
  display_ = next;
  scaled_ = QImage();
  update();
  emit displayChanged(display_);
}

void FisheyeView::resizeEvent(QResizeEvent*) {
  const QSize hint = undistort_button_->sizeHint();
  undistort_button_->setGeometry(width() - hint.width() - 6, 6, hint.width(), hint.height());
}

QImage FisheyeView::undistorted(const QSize& target) {
  const QImage frame = image_.format() == QImage::Format_BGR888
                           ? image_
                           : image_.convertToFormat(QImage::Format_BGR888);
  if (map_frame_size_ != frame.size() || map_target_size_ != target) {
    // Intrinsics scaled to this frame's size, in case the camera sends a reduced copy.
    const double sx = double(frame.width()) / lens_->width;
    const double sy = double(frame.height()) / lens_->height;
    const cv::Matx33d k(lens_->fx * sx, 0, (lens_->cx + 0.5) * sx - 0.5, 0, lens_->fy * sy,
                        (lens_->cy + 0.5) * sy - 0.5, 0, 0, 1);
    const cv::Vec4d d(lens_->k[0], lens_->k[1], lens_->k[2], lens_->k[3]);
    // A pinhole whose width spans kUndistortedFovDeg, centred in the target.
    const double f = 0.5 * target.width() / std::tan(0.5 * kUndistortedFovDeg * M_PI / 180.0);
    const cv::Matx33d p(f, 0, 0.5 * target.width() - 0.5, 0, f, 0.5 * target.height() - 0.5, 0, 0,
                        1);
    cv::fisheye::initUndistortRectifyMap(k, d, cv::Matx33d::eye(), p,
                                         cv::Size(target.width(), target.height()), CV_16SC2,
                                         map_xy_, map_frac_);
    map_frame_size_ = frame.size();
    map_target_size_ = target;
  }
  QImage out(target, QImage::Format_BGR888);
  const cv::Mat src(frame.height(), frame.width(), CV_8UC3, const_cast<uchar*>(frame.constBits()),
                    static_cast<std::size_t>(frame.bytesPerLine()));
  cv::Mat dst(out.height(), out.width(), CV_8UC3, out.bits(),
              static_cast<std::size_t>(out.bytesPerLine()));
  cv::remap(src, dst, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

QImage FisheyeView::imageFromBgr24(std::shared_ptr<const std::vector<std::uint8_t>> pixels,
                                   int width, int height) {
  if (!pixels || width <= 0 || height <= 0 ||
      pixels->size() < std::size_t(width) * std::size_t(height) * 3) {
    return {};
  }
  const std::uint8_t* data = pixels->data();
  // QImage only reads the buffer; the heap-held shared_ptr keeps it alive until the last copy goes.
  auto* owner = new std::shared_ptr<const std::vector<std::uint8_t>>(std::move(pixels));
  return QImage(data, width, height, width * 3, QImage::Format_BGR888, &release_pixels, owner);
}

void FisheyeView::setFrame(const QImage& image, const FrameStats& stats) {
  image_ = image;
  scaled_ = QImage();
  stats_ = stats;
  update();
}

void FisheyeView::setStats(const FrameStats& stats) {
  stats_ = stats;
  update();
}

QRect FisheyeView::imageRect() const {
  if (image_.isNull()) return {};
  const QSize fitted = image_.size().scaled(size(), Qt::KeepAspectRatio);
  return QRect(QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted);
}

QStringList FisheyeView::overlayLines() const {
  QStringList lines;
  QString rate = tr("%1 fps").arg(stats_.measured_fps, 0, 'f', 1);
  if (stats_.nominal_fps > 0.0) rate += tr(" (nominal %1)").arg(stats_.nominal_fps, 0, 'f', 0);
  lines << rate;
  lines << tr("%1 frames \u00B7 %2 dropped").arg(stats_.frames_received).arg(stats_.frames_dropped);
  if (stats_.frame_age_ns > kStaleAfterNs) lines << no_data_for_text(stats_.frame_age_ns);
  if (display_ == FisheyeDisplay::Undistorted) {
    lines << tr("undistorted: %1\u00B0 perspective").arg(kUndistortedFovDeg, 0, 'f', 0);
  }
  return lines;
}

void FisheyeView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(0x20, 0x20, 0x20));
  if (image_.isNull()) {
    p.setPen(QColor(0xc0, 0xc0, 0xc0));
    p.drawText(rect(), Qt::AlignCenter, tr("waiting for the fisheye camera\u2026"));
  } else {
    // Scaled once per frame and size: stats refresh the overlay 30 times a
    // second, and smooth-scaling 800x800 on every repaint costs milliseconds.
    const QRect target = imageRect();
    if (scaled_.size() != target.size()) {
      scaled_ = display_ == FisheyeDisplay::Undistorted
                    ? undistorted(target.size())
                    : image_.scaled(target.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    }
    p.drawImage(target.topLeft(), scaled_);
  }
  // Overlay box, top-left, light text on translucent black: readable on any image.
  const QStringList lines = overlayLines();
  const QFontMetrics fm(font());
  int box_w = 0;
  for (const auto& l : lines) box_w = std::max(box_w, fm.horizontalAdvance(l));
  const QRect box(6, 6, box_w + 14, fm.height() * int(lines.size()) + 8);
  p.fillRect(box, QColor(0, 0, 0, 170));
  const bool stale = stats_.frame_age_ns > kStaleAfterNs;
  for (int i = 0; i < lines.size(); ++i) {
    const bool alert = (i == 1 && stats_.frames_dropped > 0) || (i == 2 && stale);
    p.setPen(alert ? QColor(0xff, 0x9f, 0x43) : QColor(0xf0, 0xf0, 0xf0));
    p.drawText(QRect(box.left() + 7, box.top() + 4 + i * fm.height(), box_w + 2, fm.height()),
               Qt::AlignLeft | Qt::AlignVCenter, lines[i]);
  }
}

}  // namespace seedumi
