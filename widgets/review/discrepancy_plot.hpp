#pragma once
// |human - robot| over the whole episode: RMS over the 20 joints per time bin
// (filled) and the largest single joint (line), on the same horizontal scale
// as the review timeline so the two read together. Playhead and trim shown.
#include <cstdint>

#include <QString>
#include <QWidget>

#include "core/review/discrepancy.hpp"

namespace seedumi {

class DiscrepancyPlot : public QWidget {
  Q_OBJECT
 public:
  // Same horizontal margins as ReviewTimeline, so times line up.
  static constexpr int kMarginPx = 10;

  explicit DiscrepancyPlot(QWidget* parent = nullptr);

  void setSeries(DiscrepancySeries series, std::int64_t duration_ns, QString caption);
  void clearSeries(QString why);  // shown instead of a plot
  void setPlayheadNs(std::int64_t t_ns);
  void setTrim(const TrimSpan& trim);
  bool hasSeries() const { return !series_.bins.empty(); }
  const DiscrepancySeries& series() const { return series_; }
  QString caption() const { return caption_; }
  QRect plotRect() const;

  QSize sizeHint() const override { return {800, 110}; }
  QSize minimumSizeHint() const override { return {200, 70}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  int xForTime(std::int64_t t_ns) const;
  DiscrepancySeries series_;
  std::int64_t duration_ns_ = 0;
  std::int64_t playhead_ns_ = 0;
  TrimSpan trim_;
  QString caption_;
  float y_max_rad_ = 0.1f;
};

}  // namespace seedumi
