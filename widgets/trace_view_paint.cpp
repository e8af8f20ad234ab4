// TraceView's painting: the legend, the grid of small multiples, the focused
// joint, and the traces themselves. State and layout live in trace_view.cpp.
#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QToolButton>

#include "widgets/trace_colors.hpp"
#include "widgets/trace_view.hpp"

namespace seedumi {
namespace {

// A run of empty columns longer than this much time is a real gap in the data, not
// just columns narrower than the sample period: the line breaks there.
constexpr std::int64_t kGapBreakNs = 100'000'000;

double nice_step(double span, int wanted_ticks) {
  const double raw = span / std::max(1, wanted_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

void TraceView::paintTraces(QPainter& p, const QRect& plot, Range range, double pen_width,
                            Columns human, Columns robot) const {
  int columns = plot.width();
  for (const Columns side : {human, robot}) {
    if (!side.empty()) columns = std::min(columns, static_cast<int>(side.size()));
  }
  if ((human.empty() && robot.empty()) || columns <= 0 || plot.height() <= 0) return;
  const double span = range.upper - range.lower;
  const int max_gap = std::max<int>(
      1, static_cast<int>(static_cast<double>(columns) * double(kGapBreakNs) / double(window_ns_)));
  // Thin traces are drawn in whole pixels, without antialiasing: integer
  // vertices take the raster engine's Bresenham path, and points that land on
  // the same pixel are dropped, so a column costs one to four vertices. The
  // one focused plot draws a wider, antialiased pen on fractional vertices.
  const bool thin = pen_width <= 1.0;
  const double scale = thin ? 16.0 : 256.0;  // subpixel bits of the stored vertices
  // Vertices as fixed-point pixels, clamped far outside the plot: a wild sample
  // must not overflow the cast, and off-plot is clipped anyway.
  const double y_lo = plot.top() - 4.0 * plot.height();
  const double y_hi = plot.bottom() + 4.0 * plot.height();
  const auto y_of = [&](float v) {
    const double y =
        thin ? plot.bottom() - (static_cast<double>(v) - range.lower) / span * (plot.height() - 1)
             : plot.bottom() + 1.0 - (static_cast<double>(v) - range.lower) / span * plot.height();
    return static_cast<int>(std::lround(std::clamp(y, y_lo, y_hi) * (thin ? 1.0 : scale)));
  };
  const auto x_of = [&](int i) {
    return thin ? plot.left() + i : (plot.left() * 2 + i * 2 + 1) * 128;
  };
  std::vector<QPoint>& pts = scratch_points_;
  // Run r is pts[runs[r], runs[r + 1]): a line or polygon of its own.
  std::vector<int>& runs = scratch_runs_;
  const auto push = [&](int x, int y) {
    if (static_cast<int>(pts.size()) == runs.back() || pts.back() != QPoint(x, y)) {
      pts.emplace_back(x, y);
    }
  };
  const auto draw_runs = [&](bool polygon) {
    for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
      const int count = runs[r + 1] - runs[r];
      if (count < (polygon ? 4 : 2)) continue;
      const QPoint* first = pts.data() + runs[r];
      if (thin) {
        if (polygon) {
          p.drawPolygon(first, count);
        } else {
          p.drawPolyline(first, count);
        }
        continue;
      }
      QPolygonF poly(count);
      for (int k = 0; k < count; ++k) poly[k] = QPointF(first[k]) / scale;
      if (polygon) {
        p.drawPolygon(poly);
      } else {
        p.drawPolyline(poly);
      }
    }
  };

  p.save();
  p.setClipRect(plot);
  runs.assign(1, 0);
  if (!human.empty() && !robot.empty()) {
    // Discrepancy band: one polygon per run of columns where both sides have data,
    // bridging short gaps exactly as the traces do, so band and lines break together.
    p.setPen(Qt::NoPen);
    // Opaque, the translucent fill already blended over the plot's background:
    // the same colour, but the raster engine fills opaque spans inline where it
    // hands translucent ones to its thread pool (costly on a loaded machine).
    // The one visible difference: the dashed zero line does not show through.
    const QColor fill = trace_colors::discrepancy_fill();
    const QColor under = trace_colors::plot_background();
    const double alpha = fill.alphaF();
    const auto mix = [&](int a, int b) {
      return static_cast<int>(std::lround(alpha * a + (1.0 - alpha) * b));
    };
    p.setBrush(QColor(mix(fill.red(), under.red()), mix(fill.green(), under.green()),
                      mix(fill.blue(), under.blue())));
    // Without antialiasing: the traces drawn on top give the band its edges.
    p.setRenderHint(QPainter::Antialiasing, false);
    // Per run: the human edge left to right, then the robot edge back.
    std::vector<QPoint>& bottom = scratch_bottom_;
    pts.clear();
    bottom.clear();
    runs.assign(1, 0);
    const auto flush = [&] {
      if (bottom.empty()) return;
      pts.insert(pts.end(), bottom.rbegin(), bottom.rend());
      bottom.clear();
      runs.push_back(static_cast<int>(pts.size()));
    };
    int band_gap = 0;
    for (int i = 0; i < columns; ++i) {
      const DecimatedColumn& h = human[static_cast<std::size_t>(i)];
      const DecimatedColumn& r = robot[static_cast<std::size_t>(i)];
      if (h.empty() || r.empty()) {
        if (++band_gap > max_gap) flush();
        continue;
      }
      band_gap = 0;
      pts.emplace_back(x_of(i), y_of(h.last));
      bottom.emplace_back(x_of(i), y_of(r.last));
    }
    flush();
    draw_runs(true);
  }
  // Robot first so the human reference stays on top where they coincide.
  p.setBrush(Qt::NoBrush);
  for (const Columns* side : {&robot, &human}) {
    if (side->empty()) continue;
    pts.clear();
    runs.assign(1, 0);
    int empty_run = 0;
    for (int i = 0; i < columns; ++i) {
      const DecimatedColumn& c = (*side)[static_cast<std::size_t>(i)];
      if (c.empty()) {
        ++empty_run;
        continue;
      }
      if (empty_run > max_gap && static_cast<int>(pts.size()) > runs.back()) {
        runs.push_back(static_cast<int>(pts.size()));
      }
      empty_run = 0;
      const int x = x_of(i);
      // first -> min -> max -> last covers the column's whole range; the
      // spike of one sample is its min or max, so it is drawn.
      push(x, y_of(c.first));
      push(x, y_of(c.min));
      push(x, y_of(c.max));
      push(x, y_of(c.last));
    }
    runs.push_back(static_cast<int>(pts.size()));
    QPen pen(side == &human ? trace_colors::human() : trace_colors::robot(), pen_width);
    pen.setCosmetic(thin);
    p.setRenderHint(QPainter::Antialiasing, !thin);
    p.setPen(pen);
    draw_runs(false);
  }
  p.restore();
}

void TraceView::paintLegend(QPainter& p, const QRect& area) const {
  p.save();
  const QFontMetrics fm(font());
  int x = area.left() + 8;
  const int mid = area.center().y();
  const auto swatch = [&](const QColor& c, const QString& text, bool filled) {
    if (filled) {
      p.fillRect(QRect(x, mid - 5, 18, 10), c);
    } else {
      p.setPen(QPen(c, 2.5));
      p.drawLine(x, mid, x + 18, mid);
    }
    x += 23;
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(QRect(x, area.top(), fm.horizontalAdvance(text) + 2, area.height()),
               Qt::AlignVCenter | Qt::AlignLeft, text);
    x += fm.horizontalAdvance(text) + 16;
  };
  const bool side_by_side = arrangement_ == TraceArrangement::SideBySide;
  swatch(trace_colors::human(), side_by_side ? tr("human side (left)") : tr("human side"), false);
  swatch(trace_colors::robot(), side_by_side ? tr("robot side (right)") : tr("robot side"), false);
  if (!side_by_side) swatch(trace_colors::discrepancy_legend(), tr("discrepancy"), true);
  const double window_s = double(window_ns_) * 1e-9;
  QString hint = focused_ == kNoFocus
                     ? tr("last %1 s \u00B7 double-click a joint to focus").arg(window_s, 0, 'g', 3)
                     : tr("last %1 s").arg(window_s, 0, 'g', 3);
  if (source_ == nullptr) hint = tr("no source connected");
  p.setPen(palette().color(QPalette::PlaceholderText));
  const int right = focused_ == kNoFocus ? area.right() - 8 : back_button_->geometry().left() - 12;
  p.drawText(QRect(x, area.top(), std::max(0, right - x), area.height()),
             Qt::AlignVCenter | Qt::AlignRight, hint);
  p.restore();
}

void TraceView::paintCellBackground(QPainter& p, int channel, const QRect& cell,
                                    bool has_data) const {
  const QRect frame = cellFrameRect(cell);
  const QRect label(frame.left() + 2, cell.top() + kCellMarginPx, frame.width() - 4,
                    kCellLabelHeightPx);
  const TraceChannel& ch = channels_[static_cast<std::size_t>(channel)];
  p.save();
  QFont small = font();
  small.setPointSizeF(std::max(7.0, small.pointSizeF() * 0.88));
  p.setFont(small);
  p.setPen(palette().color(QPalette::WindowText));
  p.drawText(label, Qt::AlignLeft | Qt::AlignVCenter, ch.name);
  for (const QRect& plot : splitPlot(frame, kSideGapPx)) {
    p.fillRect(plot, trace_colors::plot_background());
    p.setPen(trace_colors::plot_frame());
    p.drawRect(plot.adjusted(0, 0, -1, -1));
    if (ch.lower < 0.0 && ch.upper > 0.0) {
      // Zero line: where the joint is at its rest pose.
      const int y0 =
          plot.bottom() - static_cast<int>(-ch.lower / (ch.upper - ch.lower) * plot.height());
      p.setPen(QPen(trace_colors::grid_line(), 1, Qt::DashLine));
      p.drawLine(plot.left() + 1, y0, plot.right() - 1, y0);
    }
    if (!has_data) {
      p.setPen(palette().color(QPalette::PlaceholderText));
      p.drawText(plot, Qt::AlignCenter, tr("no data"));
    }
  }
  p.restore();
}

void TraceView::paintCell(QPainter& p, int channel, const QRect& cell, Columns human,
                          Columns robot) const {
  const QRect frame = cellFrameRect(cell);
  const QRect label(frame.left() + 2, cell.top() + kCellMarginPx, frame.width() - 4,
                    kCellLabelHeightPx);
  const TraceChannel& ch = channels_[static_cast<std::size_t>(channel)];
  p.save();
  QFont small = font();
  small.setPointSizeF(std::max(7.0, small.pointSizeF() * 0.88));
  p.setFont(small);
  p.setPen(palette().color(QPalette::PlaceholderText));
  p.drawText(label, Qt::AlignRight | Qt::AlignVCenter,
             QStringLiteral("\u0394 %1 rad").arg(latestDiscrepancyRad(channel), 0, 'f', 2));
  const Range range{ch.lower, ch.upper};
  const std::vector<QRect> plots = splitPlot(frame, kSideGapPx);
  if (plots.size() == 1) {
    paintTraces(p, plots[0].adjusted(1, 1, -1, -1), range, 1.0, human, robot);
  } else {
    paintTraces(p, plots[0].adjusted(1, 1, -1, -1), range, 1.0, human, {});
    paintTraces(p, plots[1].adjusted(1, 1, -1, -1), range, 1.0, {}, robot);
  }
  p.restore();
}

void TraceView::paintAxes(QPainter& p, const QRect& plot, Range range) const {
  p.fillRect(plot, trace_colors::plot_background());
  const double step = nice_step(range.upper - range.lower, 6);
  p.setPen(QPen(trace_colors::grid_line(), 1, Qt::DotLine));
  for (double v = std::ceil(range.lower / step) * step; v <= range.upper; v += step) {
    const int y = plot.bottom() -
                  static_cast<int>((v - range.lower) / (range.upper - range.lower) * plot.height());
    p.drawLine(plot.left(), y, plot.right(), y);
  }
  const double window_s = double(window_ns_) * 1e-9;
  const double t_step = nice_step(window_s, plot.width() > 400 ? 5 : 3);
  for (double t = 0.0; t <= window_s + 1e-9; t += t_step) {
    const int x = plot.right() - static_cast<int>(t / window_s * plot.width());
    p.setPen(QPen(trace_colors::grid_line(), 1, Qt::DotLine));
    p.drawLine(x, plot.top(), x, plot.bottom());
    // The right-hand plot of a side-by-side pair leaves its oldest label out: it
    // would sit on the left plot's "now".
    if (t > window_s - 1e-9 && plot.left() > kFocusAxisLeftPx) continue;
    p.setPen(palette().color(QPalette::WindowText));
    const QString text = t == 0.0 ? tr("now") : tr("\u2212%1 s").arg(t, 0, 'g', 3);
    p.drawText(QRect(x - 40, plot.bottom() + 4, 80, kFocusAxisBottomPx - 6),
               Qt::AlignHCenter | Qt::AlignTop, text);
  }
  p.setPen(trace_colors::plot_frame());
  p.drawRect(plot.adjusted(0, 0, -1, -1));
}

void TraceView::paintFocus(QPainter& p) const {
  const std::vector<QRect> plots = splitPlot(focusPlotArea(), kFocusSideGapPx);
  if (plots.front().width() <= 2 || plots.front().height() <= 0) return;
  const TraceChannel& ch = channels_[static_cast<std::size_t>(focused_)];
  const int columns = plots.front().width() - 2;
  const auto human = decimateOne(TraceSide::Human, focused_, columns);
  const auto robot = decimateOne(TraceSide::Robot, focused_, columns);
  // One range for both plots, so side by side they still compare by eye.
  const Range range = fittedRange(focused_, human, robot);
  p.save();
  QFont title = font();
  title.setBold(true);
  p.setFont(title);
  p.setPen(palette().color(QPalette::WindowText));
  const QRect& first = plots.front();
  p.drawText(
      QRect(first.left(), kLegendHeightPx, width() - first.left() - 12, kCellLabelHeightPx + 2),
      Qt::AlignLeft | Qt::AlignVCenter,
      tr("%1   (\u0394 human \u2212 robot: %2 rad)")
          .arg(ch.name)
          .arg(latestDiscrepancyRad(focused_), 0, 'f', 3));
  p.setFont(font());
  // Value labels once, left of the first plot: both plots share the range.
  const QFontMetrics fm(font());
  const double step = nice_step(range.upper - range.lower, 6);
  p.setPen(palette().color(QPalette::WindowText));
  for (double v = std::ceil(range.lower / step) * step; v <= range.upper; v += step) {
    const int y = first.bottom() - static_cast<int>((v - range.lower) /
                                                    (range.upper - range.lower) * first.height());
    p.drawText(QRect(0, y - fm.height() / 2, kFocusAxisLeftPx - 6, fm.height()),
               Qt::AlignRight | Qt::AlignVCenter,
               QString::number(std::abs(v) < 1e-9 ? 0.0 : v, 'f', 2));
  }
  p.save();
  p.translate(12, first.center().y());
  p.rotate(-90);
  p.drawText(QRect(-60, -8, 120, 16), Qt::AlignCenter, tr("angle (rad)"));
  p.restore();
  for (std::size_t i = 0; i < plots.size(); ++i) {
    paintAxes(p, plots[i], range);
    const QRect inner = plots[i].adjusted(1, 1, -1, -1);
    if (plots.size() == 1) {
      paintTraces(p, inner, range, 1.6, human, robot);
    } else {
      paintTraces(p, inner, range, 1.6, i == 0 ? Columns(human) : Columns{},
                  i == 0 ? Columns{} : Columns(robot));
    }
  }
  p.restore();
}

void TraceView::ensureGridBackground(bool has_data) {
  const qreal dpr = devicePixelRatioF();
  const QSize pixels = (QSizeF(size()) * dpr).toSize();
  if (background_valid_ && background_has_data_ == has_data && background_.size() == pixels) {
    return;
  }
  // RGB32: opaque, so drawing it back is a plain copy per row.
  background_ = QImage(pixels, QImage::Format_RGB32);
  background_.setDevicePixelRatio(dpr);
  QPainter p(&background_);
  p.fillRect(rect(), palette().color(QPalette::Window));
  p.setRenderHint(QPainter::Antialiasing, true);
  paintLegend(p, QRect(0, 0, width(), kLegendHeightPx));
  if (visibleChannelCount() == 0) {
    p.setPen(palette().color(QPalette::PlaceholderText));
    p.drawText(gridArea(), Qt::AlignCenter, tr("No joint selected: pick fingers or joints above."));
  }
  for (int c = 0; c < channelCount(); ++c) {
    if (channelVisible(c)) paintCellBackground(p, c, cellRect(c), has_data);
  }
  background_valid_ = true;
  background_has_data_ = has_data;
}

void TraceView::paintEvent(QPaintEvent*) {
  if (focused_ != kNoFocus) {
    QPainter p(this);
    p.fillRect(rect(), palette().color(QPalette::Window));
    p.setRenderHint(QPainter::Antialiasing, true);
    paintLegend(p, QRect(0, 0, width(), kLegendHeightPx));
    paintFocus(p);
    return;
  }
  const bool has_data = buffer(TraceSide::Human).rows() > 0 || buffer(TraceSide::Robot).rows() > 0;
  ensureGridBackground(has_data);
  QPainter p(this);
  // In bands of 64 rows: Qt's raster engine hands a blit taller than ~96 rows to
  // its thread pool, and on a loaded machine waking those threads costs more
  // wall time than the copy itself (~0.1 ms).
  constexpr int kBlitRowsPx = 64;
  for (int y = 0; y < height(); y += kBlitRowsPx) {
    const QRect band(0, y, width(), std::min(kBlitRowsPx, height() - y));
    p.drawImage(band, background_,
                QRectF(QPointF(band.topLeft()) * background_.devicePixelRatio(),
                       QSizeF(band.size()) * background_.devicePixelRatio()));
  }
  if (!has_data || visibleChannelCount() == 0) return;
  // Every plot has the same width, so one set of columns per side serves all
  // multiples; it is kept between frames and only the new rows are folded in.
  int first_shown = 0;
  while (!channelVisible(first_shown)) ++first_shown;
  const int columns = std::max(0, cellPlotRects(first_shown).front().width() - 2);
  const Columns human = gridColumns(TraceSide::Human, columns);
  const Columns robot = gridColumns(TraceSide::Robot, columns);
  const auto n = static_cast<std::size_t>(columns);
  if (human.size() < channels_.size() * n || robot.size() < channels_.size() * n) return;
  for (int c = 0; c < channelCount(); ++c) {
    if (!channelVisible(c)) continue;
    const std::size_t at = static_cast<std::size_t>(c) * n;
    paintCell(p, c, cellRect(c), human.subspan(at, n), robot.subspan(at, n));
  }
}

}  // namespace seedumi
