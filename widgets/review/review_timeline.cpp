#include "widgets/review/review_timeline.hpp"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>

#include "widgets/trace_colors.hpp"

namespace seedumi {
namespace {

constexpr int kMarginPx = 10;
constexpr int kTrackTopPx = 6;
constexpr int kTrackHeightPx = 22;

QColor playhead_color() {
  return QColor(0xd6, 0x27, 0x28);
}
QColor trimmed_away() {
  return QColor(0x60, 0x60, 0x60, 150);
}
QColor kept_span() {
  return QColor(0xe8, 0xf1, 0xfa);
}
QColor marker_color() {
  return QColor(0x2c, 0xa0, 0x2c);
}
QColor trim_bracket() {
  return QColor(0x33, 0x33, 0x33);
}

// A tick every 1, 2, 5, 10, ... seconds so that labels stay ~80 px apart.
double tick_step_s(double duration_s, int width_px) {
  const double wanted = duration_s * 80.0 / std::max(1, width_px);
  for (double base = 0.1;; base *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (base * m >= wanted) return base * m;
    }
  }
}

}  // namespace

ReviewTimeline::ReviewTimeline(QWidget* parent) : QWidget(parent) {
  setFocusPolicy(Qt::ClickFocus);
  setMouseTracking(false);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setFixedHeight(56);
}

void ReviewTimeline::setDurationNs(std::int64_t duration_ns) {
  duration_ns_ = std::max<std::int64_t>(0, duration_ns);
  update();
}

void ReviewTimeline::setPlayheadNs(std::int64_t t_ns) {
  playhead_ns_ = t_ns;
  update();
}

void ReviewTimeline::setTrim(const TrimSpan& trim) {
  trim_ = trim;
  update();
}

void ReviewTimeline::setMarkers(std::vector<std::int64_t> markers_ns) {
  std::sort(markers_ns.begin(), markers_ns.end());
  markers_ns_ = std::move(markers_ns);
  update();
}

QRect ReviewTimeline::trackRect() const {
  return {kMarginPx, kTrackTopPx, std::max(1, width() - 2 * kMarginPx), kTrackHeightPx};
}

int ReviewTimeline::xForTime(std::int64_t t_ns) const {
  const QRect r = trackRect();
  if (duration_ns_ <= 0) return r.left();
  const double f = std::clamp(double(t_ns) / double(duration_ns_), 0.0, 1.0);
  return r.left() + static_cast<int>(std::lround(f * (r.width() - 1)));
}

std::int64_t ReviewTimeline::timeForX(int x) const {
  const QRect r = trackRect();
  const double f = std::clamp(double(x - r.left()) / std::max(1, r.width() - 1), 0.0, 1.0);
  return static_cast<std::int64_t>(std::llround(f * double(duration_ns_)));
}

void ReviewTimeline::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const QRect track = trackRect();
  p.fillRect(track, kept_span());
  if (duration_ns_ > 0) {
    // Trimmed-away parts: shaded, so the kept span reads at a glance.
    const TimeSpan kept = effective_span(trim_, duration_ns_);
    if (kept.begin_ns > 0) {
      p.fillRect(
          QRect(QPoint(track.left(), track.top()), QPoint(xForTime(kept.begin_ns), track.bottom())),
          trimmed_away());
    }
    if (kept.end_ns < duration_ns_) {
      p.fillRect(
          QRect(QPoint(xForTime(kept.end_ns), track.top()), QPoint(track.right(), track.bottom())),
          trimmed_away());
    }
    p.setPen(QPen(trim_bracket(), 2));
    const auto bracket = [&](std::int64_t t, int dir) {
      const int x = xForTime(t);
      p.drawLine(x, track.top() - 3, x, track.bottom() + 3);
      p.drawLine(x, track.top() - 3, x + 5 * dir, track.top() - 3);
      p.drawLine(x, track.bottom() + 3, x + 5 * dir, track.bottom() + 3);
    };
    if (trim_.in_ns) bracket(*trim_.in_ns, 1);
    if (trim_.out_ns) bracket(*trim_.out_ns, -1);

    p.setPen(QPen(marker_color(), 2));
    for (std::int64_t m : markers_ns_) {
      const int x = xForTime(m);
      p.drawLine(x, track.top() + 2, x, track.bottom() - 2);
      p.setBrush(marker_color());
      p.drawPolygon(QPolygon(
          {QPoint(x - 4, track.top()), QPoint(x + 4, track.top()), QPoint(x, track.top() + 5)}));
    }

    // Time ticks below the track.
    const double duration_s = double(duration_ns_) * 1e-9;
    const double step = tick_step_s(duration_s, track.width());
    p.setPen(palette().color(QPalette::WindowText));
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.85));
    p.setFont(f);
    for (double s = 0.0; s <= duration_s + 1e-9; s += step) {
      const int x = xForTime(static_cast<std::int64_t>(s * 1e9));
      p.drawLine(x, track.bottom() + 1, x, track.bottom() + 5);
      const QString label = step < 1.0 ? QString::number(s, 'f', 1) : QString::number(s, 'f', 0);
      p.drawText(QRect(x - 30, track.bottom() + 6, 60, 16), Qt::AlignHCenter | Qt::AlignTop,
                 label + " s");
    }
  }
  p.setPen(trace_colors::plot_frame());
  p.setBrush(Qt::NoBrush);
  p.drawRect(track.adjusted(0, 0, -1, -1));
  // Playhead last, on top of everything.
  const int x = xForTime(playhead_ns_);
  p.setPen(QPen(playhead_color(), 2));
  p.drawLine(x, track.top() - 4, x, track.bottom() + 4);
  p.setBrush(playhead_color());
  p.drawPolygon(QPolygon({QPoint(x - 5, 0), QPoint(x + 5, 0), QPoint(x, kTrackTopPx)}));
}

void ReviewTimeline::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || duration_ns_ <= 0) return;
  dragging_ = true;
  emit scrubRequested(timeForX(event->position().toPoint().x()));
}

void ReviewTimeline::mouseMoveEvent(QMouseEvent* event) {
  if (dragging_) emit scrubRequested(timeForX(event->position().toPoint().x()));
}

void ReviewTimeline::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && dragging_) {
    dragging_ = false;
    emit scrubFinished();
  }
}

}  // namespace seedumi
