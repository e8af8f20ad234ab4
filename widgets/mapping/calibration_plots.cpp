#include "widgets/mapping/calibration_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QPainter>
#include <QPainterPath>

#include "widgets/trace_colors.hpp"

namespace seedumi {
namespace {

constexpr int kTitleH = 18;

void draw_frame(QPainter& p, const QRect& plot) {
  p.fillRect(plot, trace_colors::plot_background());
  p.setPen(trace_colors::plot_frame());
  p.drawRect(plot.adjusted(0, 0, -1, -1));
}

void draw_title(QPainter& p, const QRect& r, const QString& title) {
  QFont f = p.font();
  f.setBold(true);
  p.setFont(f);
  p.setPen(QColor(40, 40, 40));
  p.drawText(QRect(r.left(), r.top(), r.width(), kTitleH), Qt::AlignLeft | Qt::AlignVCenter, title);
  f.setBold(false);
  p.setFont(f);
}

// A legend row at the top right: a colour swatch and a name per entry.
void draw_legend(QPainter& p, const QRect& area, const std::vector<std::pair<QString, QColor>>& e) {
  const QFontMetrics fm = p.fontMetrics();
  int x = area.right() - 4;
  for (auto it = e.rbegin(); it != e.rend(); ++it) {
    const int w = fm.horizontalAdvance(it->first);
    x -= w;
    p.setPen(QColor(50, 50, 50));
    p.drawText(QRect(x, area.top(), w, kTitleH), Qt::AlignVCenter, it->first);
    x -= 16;
    p.fillRect(QRect(x, area.top() + 5, 12, 8), it->second);
    x -= 12;
  }
}

QString format_value(double v) {
  if (!std::isfinite(v)) return QStringLiteral("\u2013");
  if (std::abs(v) >= 100) return QString::number(v, 'f', 0);
  if (std::abs(v) >= 0.01 || v == 0.0) return QString::number(v, 'f', 3);
  if (std::abs(v) >= 0.001) return QString::number(v, 'f', 4);  // RMSEs of a few mrad
  return QString::number(v, 'e', 1);
}

}  // namespace

QColor mapping_colour(const QString& name) {
  if (name == QLatin1String("p_plus")) return trace_colors::robot();
  if (name == QLatin1String("p_minus")) return QColor(0xff, 0xbb, 0x78);
  if (name == QLatin1String("polynomial")) return QColor(0x8c, 0x8c, 0x8c);
  return QColor(0x9a, 0x6a, 0x3a);
}

QString mapping_label(const QString& name) {
  if (name == QLatin1String("p_plus")) return QStringLiteral("P+");
  if (name == QLatin1String("p_minus")) return QStringLiteral("P\u2212");
  if (name == QLatin1String("polynomial")) return QStringLiteral("polynomial");
  if (name == QLatin1String("robot_unit_inverse")) return QStringLiteral("oracle inverse");
  if (name == QLatin1String("p_minus_offset")) return QStringLiteral("P\u2212 + offset");
  if (name == QLatin1String("polynomial_paired")) return QStringLiteral("paired polynomial");
  return name;
}

// ---------------------------------------------------------------------------------------------

LossCurvePlot::LossCurvePlot(QString title, QWidget* parent)
    : QWidget(parent), title_(std::move(title)) {}

void LossCurvePlot::setSeries(std::vector<PlotSeries> series) {
  series_ = std::move(series);
  update();
}

void LossCurvePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  draw_title(p, rect(), title_);
  std::vector<std::pair<QString, QColor>> legend;
  for (const auto& s : series_) legend.emplace_back(s.name, s.colour);
  draw_legend(p, rect(), legend);
  const QRect plot = rect().adjusted(52, kTitleH + 4, -8, -20);
  draw_frame(p, plot);
  std::size_t n = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : series_) {
    n = std::max(n, s.values.size());
    for (const double v : s.values)
      if (std::isfinite(v) && v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  p.setPen(QColor(90, 90, 90));
  if (n == 0 || !std::isfinite(lo)) {
    p.drawText(plot, Qt::AlignCenter, tr("waiting for the first epoch"));
    return;
  }
  // Log scale: losses fall by orders of magnitude; a flat curve still gets a visible band.
  double llo = std::floor(std::log10(lo) * 4) / 4, lhi = std::ceil(std::log10(hi) * 4) / 4;
  if (lhi - llo < 0.25) llo -= 0.125, lhi += 0.125;
  auto y_of = [&](double v) {
    return plot.bottom() - (std::log10(v) - llo) / (lhi - llo) * (plot.height() - 1);
  };
  auto x_of = [&](std::size_t i) {
    return n <= 1 ? plot.center().x()
                  : plot.left() + double(i) / double(n - 1) * (plot.width() - 1);
  };
  p.setPen(QColor(60, 60, 60));
  for (const double l : {llo, (llo + lhi) / 2, lhi}) {
    const double y = y_of(std::pow(10.0, l));
    p.setPen(trace_colors::grid_line());
    p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    p.setPen(QColor(60, 60, 60));
    p.drawText(QRectF(0, y - 8, plot.left() - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
               format_value(std::pow(10.0, l)));
  }
  p.drawText(QRect(plot.left(), plot.bottom() + 2, plot.width(), 16), Qt::AlignCenter,
             tr("epoch (1 \u2026 %1)").arg(n));
  p.setRenderHint(QPainter::Antialiasing);
  for (const auto& s : series_) {
    QPen pen(s.colour, 2, s.style);
    p.setPen(pen);
    QPainterPath path;
    bool open = false;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = s.values[i];
      if (!std::isfinite(v) || v <= 0) {
        open = false;
        continue;
      }
      const QPointF pt(x_of(i), y_of(v));
      if (open) {
        path.lineTo(pt);
      } else {
        path.moveTo(pt);
        open = true;
      }
      p.setBrush(s.colour);
      p.drawEllipse(pt, 2.5, 2.5);
    }
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
}

// ---------------------------------------------------------------------------------------------

CommandTracePlot::CommandTracePlot(std::vector<std::size_t> joints, QWidget* parent)
    : QWidget(parent), joints_(std::move(joints)) {}

void CommandTracePlot::clear() {
  t_s_.clear();
  command_rad_.clear();
  encoder_rad_.clear();
  update();
}

void CommandTracePlot::append(double t_s, const JointVector& command_rad,
                              const JointVector& encoder_rad) {
  t_s_.push_back(t_s);
  command_rad_.push_back(command_rad);
  encoder_rad_.push_back(encoder_rad);
  while (t_s_.size() > kMaxPoints) {
    t_s_.pop_front();
    command_rad_.pop_front();
    encoder_rad_.pop_front();
  }
  update();
}

void CommandTracePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  draw_title(p, rect(), tr("Babbling: command vs robot encoder"));
  draw_legend(p, rect(),
              {{tr("command"), QColor(70, 70, 70)}, {tr("robot encoder"), trace_colors::robot()}});
  if (joints_.empty()) return;
  const QRect all = rect().adjusted(84, kTitleH + 4, -8, -18);
  const int row_h = all.height() / int(joints_.size());
  const double t0 = t_s_.empty() ? 0.0 : t_s_.front();
  const double t1 = t_s_.empty() ? 1.0 : std::max(t_s_.back(), t0 + 1e-3);
  for (std::size_t r = 0; r < joints_.size(); ++r) {
    const std::size_t j = joints_[r];
    const QRect plot(all.left(), all.top() + int(r) * row_h, all.width(), row_h - 4);
    draw_frame(p, plot);
    const JointInfo& info = HandLayout::wuji().joint(j);
    p.setPen(QColor(60, 60, 60));
    p.drawText(QRect(0, plot.top(), all.left() - 6, plot.height()),
               Qt::AlignRight | Qt::AlignVCenter,
               QString::fromUtf8(info.name.data(), int(info.name.size())));
    const double lo = info.limits.lower_rad, hi = info.limits.upper_rad;
    auto pt = [&](double t, double v) {
      return QPointF(
          plot.left() + (t - t0) / (t1 - t0) * (plot.width() - 1),
          plot.bottom() - (std::clamp(v, lo, hi) - lo) / (hi - lo) * (plot.height() - 1));
    };
    for (int side = 0; side < 2; ++side) {
      const auto& v = side == 0 ? command_rad_ : encoder_rad_;
      QPainterPath path;
      for (std::size_t i = 0; i < t_s_.size(); ++i) {
        if (i == 0)
          path.moveTo(pt(t_s_[i], v[i][j]));
        else
          path.lineTo(pt(t_s_[i], v[i][j]));
      }
      p.setPen(QPen(side == 0 ? QColor(70, 70, 70) : trace_colors::robot(), side == 0 ? 1.0 : 1.6));
      p.drawPath(path);
    }
  }
  p.setPen(QColor(60, 60, 60));
  p.drawText(QRect(all.left(), all.bottom() + 2, all.width(), 16), Qt::AlignCenter,
             t_s_.empty() ? tr("waiting for samples")
                          : tr("t = %1 \u2026 %2 s").arg(t0, 0, 'f', 0).arg(t1, 0, 'f', 0));
}

// ---------------------------------------------------------------------------------------------

MetricBarChart::MetricBarChart(QString title, QWidget* parent)
    : QWidget(parent), title_(std::move(title)) {}

void MetricBarChart::setData(QStringList groups, QStringList mappings,
                             std::vector<std::vector<double>> values) {
  groups_ = std::move(groups);
  mappings_ = std::move(mappings);
  values_ = std::move(values);
  update();
}

void MetricBarChart::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  draw_title(p, rect(), title_);
  std::vector<std::pair<QString, QColor>> legend;
  for (const auto& m : mappings_) legend.emplace_back(mapping_label(m), mapping_colour(m));
  draw_legend(p, rect(), legend);
  const QRect plot = rect().adjusted(52, kTitleH + 4, -8, -20);
  draw_frame(p, plot);
  double hi = 0.0;
  for (const auto& g : values_)
    for (const double v : g)
      if (std::isfinite(v)) hi = std::max(hi, v);
  if (values_.empty() || hi <= 0) {
    p.setPen(QColor(90, 90, 90));
    p.drawText(plot, Qt::AlignCenter, tr("no evaluation yet"));
    return;
  }
  hi *= 1.15;
  for (int k = 0; k <= 4; ++k) {
    const double v = hi * k / 4;
    const int y = plot.bottom() - int(v / hi * (plot.height() - 1));
    p.setPen(trace_colors::grid_line());
    if (k > 0 && k < 4) p.drawLine(plot.left() + 1, y, plot.right() - 1, y);
    p.setPen(QColor(60, 60, 60));
    p.drawText(QRect(0, y - 8, plot.left() - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
               format_value(v));
  }
  const int groups = int(values_.size());
  const double gw = double(plot.width()) / groups;
  for (int g = 0; g < groups; ++g) {
    const auto& vals = values_[std::size_t(g)];
    const int bars = int(vals.size());
    const double bw = gw * 0.7 / std::max(1, bars);
    const double x0 = plot.left() + g * gw + gw * 0.15;
    for (int b = 0; b < bars; ++b) {
      const double v = vals[std::size_t(b)];
      if (!std::isfinite(v)) continue;
      const double h = v / hi * (plot.height() - 1);
      const QRectF bar(x0 + b * bw + 1, plot.bottom() - h, bw - 2, h);
      p.fillRect(bar, b < mappings_.size() ? mapping_colour(mappings_[b]) : QColor(120, 120, 120));
      p.setPen(QColor(40, 40, 40));
      p.drawText(QRectF(bar.left() - 10, bar.top() - 15, bar.width() + 20, 14), Qt::AlignCenter,
                 format_value(v));
    }
    p.setPen(QColor(40, 40, 40));
    p.drawText(QRectF(plot.left() + g * gw, plot.bottom() + 2, gw, 16), Qt::AlignCenter,
               g < groups_.size() ? groups_[g] : QString());
  }
  p.save();
  p.translate(10, plot.center().y());
  p.rotate(-90);
  p.drawText(QRect(-60, -8, 120, 16), Qt::AlignCenter, tr("RMSE (rad)"));
  p.restore();
}

// ---------------------------------------------------------------------------------------------

ErrorHeatmap::ErrorHeatmap(QString title, QWidget* parent)
    : QWidget(parent), title_(std::move(title)) {}

void ErrorHeatmap::setData(QStringList rows, QStringList columns,
                           std::vector<std::vector<double>> values) {
  rows_ = std::move(rows);
  columns_ = std::move(columns);
  values_ = std::move(values);
  max_ = 0.0;
  for (const auto& r : values_)
    for (const double v : r)
      if (std::isfinite(v)) max_ = std::max(max_, v);
  update();
}

QColor ErrorHeatmap::colourFor(double fraction) {
  // Pale yellow -> orange -> dark red: a sequential scale readable in grey print too.
  static const std::array<QColor, 4> stops{QColor(0xff, 0xf7, 0xbc), QColor(0xfe, 0xc4, 0x4f),
                                           QColor(0xec, 0x70, 0x14), QColor(0x99, 0x34, 0x04)};
  const double f = std::clamp(fraction, 0.0, 1.0) * double(stops.size() - 1);
  const std::size_t i = std::min(std::size_t(f), stops.size() - 2);
  const double t = f - double(i);
  const QColor a = stops[i], b = stops[i + 1];
  return QColor(int(a.red() + (b.red() - a.red()) * t),
                int(a.green() + (b.green() - a.green()) * t),
                int(a.blue() + (b.blue() - a.blue()) * t));
}

void ErrorHeatmap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  draw_title(p, rect(), title_);
  const int header_h = 34, legend_w = 70;
  const QRect grid = rect().adjusted(104, kTitleH + header_h, -legend_w, -4);
  if (rows_.isEmpty() || columns_.isEmpty() || grid.width() <= 0) return;
  const double cw = double(grid.width()) / double(columns_.size());
  const double rh = double(grid.height()) / double(rows_.size());
  QFont small = p.font();
  small.setPointSizeF(std::max(6.0, small.pointSizeF() - 1.5));
  p.setFont(small);
  for (int c = 0; c < columns_.size(); ++c) {
    p.setPen(QColor(40, 40, 40));
    p.drawText(QRectF(grid.left() + c * cw, kTitleH, cw, header_h - 2),
               Qt::AlignCenter | Qt::TextWordWrap, columns_[c]);
  }
  for (int r = 0; r < rows_.size(); ++r) {
    p.setPen(QColor(40, 40, 40));
    p.drawText(QRectF(0, grid.top() + r * rh, grid.left() - 6, rh),
               Qt::AlignRight | Qt::AlignVCenter, rows_[r]);
    for (int c = 0; c < columns_.size(); ++c) {
      const QRectF cell(grid.left() + c * cw, grid.top() + r * rh, cw, rh);
      const double v = r < int(values_.size()) && c < int(values_[r].size())
                           ? values_[std::size_t(r)][std::size_t(c)]
                           : std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(v)) {
        p.fillRect(cell, QBrush(QColor(200, 200, 200), Qt::BDiagPattern));
        continue;
      }
      const double f = max_ > 0 ? v / max_ : 0.0;
      p.fillRect(cell, colourFor(f));
      if (rh >= 11) {
        p.setPen(f > 0.6 ? Qt::white : QColor(30, 30, 30));
        p.drawText(cell, Qt::AlignCenter, QString::number(v, 'f', 3));
      }
    }
  }
  p.setPen(QColor(255, 255, 255));
  for (int c = 1; c < columns_.size(); ++c)
    p.drawLine(QPointF(grid.left() + c * cw, grid.top()),
               QPointF(grid.left() + c * cw, grid.bottom()));
  // Legend: the scale from 0 to the largest value, in rad.
  const QRect bar(grid.right() + 14, grid.top(), 14, grid.height());
  for (int y = 0; y < bar.height(); ++y)
    p.fillRect(QRect(bar.left(), bar.bottom() - y, bar.width(), 1),
               colourFor(double(y) / std::max(1, bar.height() - 1)));
  p.setPen(QColor(40, 40, 40));
  p.drawRect(bar.adjusted(0, 0, -1, -1));
  for (int k = 0; k <= 4; ++k) {
    const int y = bar.bottom() - k * (bar.height() - 1) / 4;
    p.drawText(QRect(bar.right() + 3, y - 8, legend_w - 30, 16), Qt::AlignLeft | Qt::AlignVCenter,
               QString::number(max_ * k / 4, 'f', 3));
  }
  p.drawText(QRect(bar.left() - 8, kTitleH, legend_w, header_h - 2), Qt::AlignCenter,
             tr("RMSE\n(rad)"));
}

// ---------------------------------------------------------------------------------------------

ReplayDiscrepancyPlot::ReplayDiscrepancyPlot(QWidget* parent) : QWidget(parent) {}

void ReplayDiscrepancyPlot::setLines(std::vector<DiscrepancyLine> lines, QString caption) {
  lines_ = std::move(lines);
  caption_ = std::move(caption);
  update();
}

void ReplayDiscrepancyPlot::clearLines(QString why) {
  lines_.clear();
  caption_ = std::move(why);
  update();
}

void ReplayDiscrepancyPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  draw_title(p, rect(), caption_);
  const QRect plot =
      rect().adjusted(52, kTitleH + 4 + 16 * int(std::min<std::size_t>(lines_.size(), 4)), -8, -20);
  draw_frame(p, plot);
  double hi = 0.0, t_end = 0.0;
  for (const auto& l : lines_) {
    t_end = std::max(t_end, l.bin_s * double(l.rms_rad.size()));
    for (const double v : l.rms_rad)
      if (std::isfinite(v)) hi = std::max(hi, v);
  }
  if (lines_.empty() || hi <= 0 || t_end <= 0) return;
  hi *= 1.1;
  // Replays in shades of the robot's orange, darker for later ones; the human is the zero line.
  auto colour_of = [&](std::size_t i) {
    const QColor base = trace_colors::robot();
    return i == 0 ? base : base.darker(100 + int(i) * 35);
  };
  for (std::size_t i = 0; i < lines_.size() && i < 4; ++i) {
    const int y = kTitleH + 4 + 16 * int(i);
    p.fillRect(QRect(plot.left(), y + 4, 12, 8), colour_of(i));
    p.setPen(QColor(40, 40, 40));
    p.drawText(QRect(plot.left() + 16, y, plot.width() - 16, 16), Qt::AlignVCenter,
               tr("%1   RMS %2 rad").arg(lines_[i].name).arg(lines_[i].overall_rms_rad, 0, 'f', 4));
  }
  p.setPen(trace_colors::human());
  p.drawLine(plot.left(), plot.bottom() - 1, plot.right(), plot.bottom() - 1);
  for (int k = 0; k <= 2; ++k) {
    const double v = hi * k / 2;
    const int y = plot.bottom() - int(v / hi * (plot.height() - 1));
    p.setPen(QColor(60, 60, 60));
    p.drawText(QRect(0, y - 8, plot.left() - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v, 'f', 3));
  }
  p.drawText(QRect(plot.left(), plot.bottom() + 2, plot.width(), 16), Qt::AlignCenter,
             tr("t (s), 0 \u2026 %1   \u00B7   |human \u2212 robot| RMS over joints (rad)")
                 .arg(t_end, 0, 'f', 1));
  p.setRenderHint(QPainter::Antialiasing);
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const auto& l = lines_[i];
    QPainterPath path;
    bool open = false;
    for (std::size_t b = 0; b < l.rms_rad.size(); ++b) {
      const double v = l.rms_rad[b];
      if (!std::isfinite(v)) {
        open = false;
        continue;
      }
      const QPointF pt(plot.left() + (double(b) + 0.5) * l.bin_s / t_end * (plot.width() - 1),
                       plot.bottom() - v / hi * (plot.height() - 1));
      if (open)
        path.lineTo(pt);
      else
        path.moveTo(pt), open = true;
    }
    p.setPen(QPen(colour_of(i), 1.6));
    p.drawPath(path);
  }
}

}  // namespace seedumi
