#include "widgets/review/discrepancy_plot.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPainterPath>

#include "widgets/trace_colors.hpp"

namespace seedumi {
namespace {

constexpr int kCaptionPx = 16;

QColor rms_fill() {
  return QColor(0x94, 0x67, 0xbd, 110);
}
QColor max_line() {
  return QColor(0xd6, 0x27, 0x28);
}

}  // namespace

DiscrepancyPlot::DiscrepancyPlot(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void DiscrepancyPlot::setSeries(DiscrepancySeries series, std::int64_t duration_ns,
                                QString caption) {
  series_ = std::move(series);
  duration_ns_ = duration_ns;
  caption_ = std::move(caption);
  float top = 0.0f;
  for (const DiscrepancyBin& b : series_.bins) top = std::max(top, b.max_abs_rad);
  // A round upper bound so the axis label is readable.
  y_max_rad_ = top <= 0.0f ? 0.1f : static_cast<float>(std::ceil(top * 20.0f) / 20.0f);
  update();
}

void DiscrepancyPlot::clearSeries(QString why) {
  series_ = {};
  caption_ = std::move(why);
  update();
}

void DiscrepancyPlot::setPlayheadNs(std::int64_t t_ns) {
  playhead_ns_ = t_ns;
  update();
}

void DiscrepancyPlot::setTrim(const TrimSpan& trim) {
  trim_ = trim;
  update();
}

QRect DiscrepancyPlot::plotRect() const {
  return {kMarginPx, kCaptionPx, std::max(1, width() - 2 * kMarginPx),
          std::max(1, height() - kCaptionPx - 4)};
}

int DiscrepancyPlot::xForTime(std::int64_t t_ns) const {
  const QRect r = plotRect();
  if (duration_ns_ <= 0) return r.left();
  const double f = std::clamp(double(t_ns) / double(duration_ns_), 0.0, 1.0);
  return r.left() + static_cast<int>(std::lround(f * (r.width() - 1)));
}

void DiscrepancyPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const QRect plot = plotRect();
  p.fillRect(plot, trace_colors::plot_background());
  p.setPen(palette().color(QPalette::WindowText));
  p.drawText(QRect(kMarginPx, 0, width() - 2 * kMarginPx, kCaptionPx),
             Qt::AlignLeft | Qt::AlignVCenter, caption_);
  if (series_.bins.empty() || duration_ns_ <= 0) {
    p.setPen(trace_colors::plot_frame());
    p.drawRect(plot.adjusted(0, 0, -1, -1));
    return;
  }
  const auto y_for = [&](float v) {
    return plot.bottom() -
           static_cast<double>(std::min(v, y_max_rad_) / y_max_rad_) * (plot.height() - 2);
  };
  // Bins are far more numerous than pixels on a long episode: draw one column
  // per pixel with the column's largest RMS and largest joint (never averages).
  const int columns = plot.width();
  std::vector<float> rms(columns, -1.0f), worst(columns, -1.0f);
  for (const DiscrepancyBin& b : series_.bins) {
    if (b.pairs == 0) continue;
    // A bin wider than a pixel covers all its columns (no comb of gaps).
    const int c0 = std::clamp(xForTime(b.t_begin_ns) - plot.left(), 0, columns - 1);
    const int c1 =
        std::clamp(xForTime(b.t_begin_ns + series_.bin_ns) - plot.left() - 1, c0, columns - 1);
    for (int c = c0; c <= c1; ++c) {
      rms[c] = std::max(rms[c], b.rms_rad);
      worst[c] = std::max(worst[c], b.max_abs_rad);
    }
  }
  QPainterPath fill, worst_path;
  bool open = false;
  for (int c = 0; c < columns; ++c) {
    if (rms[c] < 0.0f) continue;
    const double x = plot.left() + c;
    p.setPen(rms_fill());
    p.drawLine(QPointF(x, plot.bottom()), QPointF(x, y_for(rms[c])));
    if (!open) {
      worst_path.moveTo(x, y_for(worst[c]));
      open = true;
    } else {
      worst_path.lineTo(x, y_for(worst[c]));
    }
  }
  p.setPen(QPen(max_line(), 1));
  p.setBrush(Qt::NoBrush);
  p.drawPath(worst_path);

  const TimeSpan kept = effective_span(trim_, duration_ns_);
  const QColor away(0x60, 0x60, 0x60, 90);
  if (kept.begin_ns > 0)
    p.fillRect(
        QRect(QPoint(plot.left(), plot.top()), QPoint(xForTime(kept.begin_ns), plot.bottom())),
        away);
  if (kept.end_ns < duration_ns_)
    p.fillRect(
        QRect(QPoint(xForTime(kept.end_ns), plot.top()), QPoint(plot.right(), plot.bottom())),
        away);

  p.setPen(trace_colors::plot_frame());
  p.drawRect(plot.adjusted(0, 0, -1, -1));
  p.setPen(palette().color(QPalette::WindowText));
  p.drawText(plot.adjusted(4, 2, -4, -2), Qt::AlignTop | Qt::AlignLeft,
             QString::number(double(y_max_rad_), 'f', 2) + " rad");
  p.drawText(plot.adjusted(4, 2, -4, -2), Qt::AlignTop | Qt::AlignRight,
             tr("fill: RMS over joints   line: worst joint"));
  const int x = xForTime(playhead_ns_);
  p.setPen(QPen(QColor(0xd6, 0x27, 0x28), 2));
  p.drawLine(x, plot.top(), x, plot.bottom());
}

}  // namespace seedumi
