#pragma once
// The latest fisheye frame, scaled to fit with its aspect kept, and the
// numbers that tell the operator whether the camera keeps up: measured frame
// rate, frames received and dropped, and how old the shown frame is. With the
// lens's intrinsics (set once) it can also show the frame undistorted: a
// perspective view of the central field, made with cv::fisheye.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <QImage>
#include <QWidget>

#include <opencv2/core/mat.hpp>

#include "core/video/fisheye_lens.hpp"

class QToolButton;

namespace seedumi {

// The lens (core/video/fisheye_lens.hpp): frames of another size than
// width x height are taken as scaled copies.

enum class FisheyeDisplay : std::uint8_t { Raw = 0, Undistorted };

struct FrameStats {
  double measured_fps = 0.0;
  double nominal_fps = 0.0;  // 0: unknown, not shown
  std::uint64_t frames_received = 0;
  std::uint64_t frames_dropped = 0;  // lost before display or refused by the recorder
  std::int64_t frame_age_ns = -1;    // -1: no frame yet
};

class FisheyeView : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::int64_t kStaleAfterNs = 500'000'000;
  // Horizontal field of the undistorted view: a pinhole cannot show 150 degrees,
  // and 120 keeps the fingers and the object at a readable scale.
  static constexpr double kUndistortedFovDeg = 120.0;

  explicit FisheyeView(QWidget* parent = nullptr);

  // Wraps tightly packed BGR24 pixels without copying; the image keeps `pixels` alive.
  // Returns a null image when the buffer is missing or too small for width x height.
  static QImage imageFromBgr24(std::shared_ptr<const std::vector<std::uint8_t>> pixels, int width,
                               int height);

  void setFrame(const QImage& image, const FrameStats& stats);
  void setStats(const FrameStats& stats);  // no new image, e.g. the camera went quiet
  const FrameStats& stats() const { return stats_; }

  // std::invalid_argument naming the field when the lens cannot be used
  // (non-positive size or focal length, non-finite values). None: no
  // undistortion (the toggle is disabled and says why).
  void setLens(std::optional<FisheyeLens> lens);
  bool canUndistort() const { return lens_.has_value(); }
  // Undistorted without a lens stays Raw.
  void setDisplay(FisheyeDisplay display);
  FisheyeDisplay display() const { return display_; }
  QToolButton* undistortButton() const { return undistort_button_; }
  // The picture as drawn now (scaled, undistorted if chosen); null without a frame.
  const QImage& shownImage() const { return scaled_; }
  bool hasFrame() const { return !image_.isNull(); }
  // Where the image is drawn: the largest rectangle of the image's aspect that fits.
  QRect imageRect() const;
  // The overlay's lines, as drawn (tests read them; operators read the pixels).
  QStringList overlayLines() const;

  QSize sizeHint() const override { return {360, 360}; }
  QSize minimumSizeHint() const override { return {160, 160}; }

 signals:
  void displayChanged(seedumi::FisheyeDisplay display);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  // image_ undistorted straight to `target` (one remap does the scaling too);
  // the maps are rebuilt only when the frame or target size changes.
  QImage undistorted(const QSize& target);

  QImage image_;
  QImage scaled_;  // image_ at imageRect()'s size; null when stale
  FrameStats stats_;
  std::optional<FisheyeLens> lens_;
  FisheyeDisplay display_ = FisheyeDisplay::Raw;
  QToolButton* undistort_button_ = nullptr;
  QSize map_frame_size_;
  QSize map_target_size_;
  cv::Mat map_xy_;    // CV_16SC2
  cv::Mat map_frac_;  // CV_16UC1
};

}  // namespace seedumi
