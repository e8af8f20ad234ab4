#pragma once
// The review's one timeline: the episode from 0 to its duration, the playhead,
// the trimmed-away parts shaded, the in and out points as brackets, markers
// as ticks. Click or drag to scrub; the widget only reports where the user
// wants to be (scrubRequested), the panel decides and calls setPlayheadNs.
#include <cstdint>
#include <vector>

#include <QWidget>

#include "core/review/trim.hpp"

namespace seedumi {

class ReviewTimeline : public QWidget {
  Q_OBJECT
 public:
  explicit ReviewTimeline(QWidget* parent = nullptr);

  void setDurationNs(std::int64_t duration_ns);
  void setPlayheadNs(std::int64_t t_ns);
  void setTrim(const TrimSpan& trim);
  void setMarkers(std::vector<std::int64_t> markers_ns);  // sorted by the widget
  std::int64_t durationNs() const { return duration_ns_; }
  std::int64_t playheadNs() const { return playhead_ns_; }
  const std::vector<std::int64_t>& markersNs() const { return markers_ns_; }

  // The horizontal pixel of time t and back (clamped to the episode), so
  // tests can click where a time is drawn.
  int xForTime(std::int64_t t_ns) const;
  std::int64_t timeForX(int x) const;
  QRect trackRect() const;

  QSize sizeHint() const override { return {800, 56}; }
  QSize minimumSizeHint() const override { return {200, 48}; }

 signals:
  void scrubRequested(std::int64_t t_ns);
  void scrubFinished();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  std::int64_t duration_ns_ = 0;
  std::int64_t playhead_ns_ = 0;
  TrimSpan trim_;
  std::vector<std::int64_t> markers_ns_;
  bool dragging_ = false;
};

}  // namespace seedumi
