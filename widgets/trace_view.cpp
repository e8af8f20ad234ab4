#include "widgets/trace_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QToolButton>

namespace seedumi {

void TraceView::SideBuffer::append(const TraceSamples& samples) {
  if (samples.t_ns.empty()) return;
  if (width == 0) width = samples.width;
  if (samples.width != width || (!t_ns.empty() && samples.t_ns.front() < t_ns.back())) {
    // A different stream or a clock that went back (a replay restarted): start over.
    width = samples.width;
    first_row = 0;
    erased = 0;
    ++generation;
    t_ns.clear();
    values.clear();
  }
  const std::size_t n =
      std::min(samples.t_ns.size(), samples.values.size() / std::max<std::size_t>(1, width));
  t_ns.insert(t_ns.end(), samples.t_ns.begin(),
              samples.t_ns.begin() + static_cast<std::ptrdiff_t>(n));
  values.insert(values.end(), samples.values.begin(),
                samples.values.begin() + static_cast<std::ptrdiff_t>(n * width));
}

void TraceView::SideBuffer::drop_before(std::int64_t t_ns_min) {
  const auto begin = t_ns.begin() + static_cast<std::ptrdiff_t>(first_row);
  first_row =
      static_cast<std::size_t>(std::lower_bound(begin, t_ns.end(), t_ns_min) - t_ns.begin());
  // Compact once the dead prefix outweighs the live rows: amortised O(1) per row.
  if (first_row > 0 && first_row >= t_ns.size() / 2) {
    t_ns.erase(t_ns.begin(), t_ns.begin() + static_cast<std::ptrdiff_t>(first_row));
    values.erase(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(first_row * width));
    erased += first_row;
    first_row = 0;
  }
}

TraceView::TraceView(std::vector<TraceChannel> channels, int grid_columns, QWidget* parent)
    : QWidget(parent),
      channels_(std::move(channels)),
      grid_columns_(std::max(1, grid_columns)),
      visible_(channels_.size(), true) {
  setFocusPolicy(Qt::StrongFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip(tr("Double-click a joint to focus it; Esc returns to all joints."));
  back_button_ = new QToolButton(this);
  back_button_->setText(tr("\u25C0 All joints (Esc)"));
  back_button_->setAutoRaise(true);
  back_button_->hide();
  connect(back_button_, &QToolButton::clicked, this, &TraceView::showAllChannels);
}

void TraceView::setSource(const TraceSource* source) {
  source_ = source;
  invalidateBackground();  // the legend says whether a source is connected
  for (auto& b : buffers_) b = SideBuffer{};
  for (auto& g : grid_columns_cache_) g.valid = false;
  refresh();
}

void TraceView::setWindowNs(std::int64_t window_ns) {
  window_ns_ = std::max<std::int64_t>(window_ns, 1'000'000);
  invalidateBackground();
  update();
}

void TraceView::refresh() {
  if (source_ != nullptr) {
    now_ns_ = source_->now_ns();
    const std::int64_t since = now_ns_ - window_ns_;
    for (const TraceSide side : {TraceSide::Human, TraceSide::Robot}) {
      SideBuffer& b = buffers_[static_cast<int>(side)];
      const std::int64_t from = b.rows() > 0 ? std::max(since, b.t_ns.back() + 1) : since;
      b.append(source_->samples_since(side, from));
      b.drop_before(since);
    }
  }
  update();
}

void TraceView::focusChannel(int channel) {
  const int next = channelVisible(channel) ? channel : kNoFocus;
  if (next == focused_) return;
  focused_ = next;
  invalidateBackground();  // the legend's hint differs
  back_button_->setVisible(focused_ != kNoFocus);
  resizeEvent(nullptr);
  update();
  emit focusChanged(focused_);
}

void TraceView::setArrangement(TraceArrangement arrangement) {
  if (arrangement == arrangement_) return;
  arrangement_ = arrangement;
  invalidateBackground();
  update();
  emit arrangementChanged(arrangement_);
}

bool TraceView::channelVisible(int channel) const {
  return channel >= 0 && channel < channelCount() && visible_[static_cast<std::size_t>(channel)];
}

void TraceView::setChannelVisible(int channel, bool visible) {
  if (channel < 0 || channel >= channelCount()) return;
  std::vector<bool> next = visible_;
  next[static_cast<std::size_t>(channel)] = visible;
  setVisibleChannels(std::move(next));
}

void TraceView::setVisibleChannels(std::vector<bool> visible) {
  if (visible.size() != channels_.size()) {
    throw std::invalid_argument("TraceView::setVisibleChannels: " + std::to_string(visible.size()) +
                                " flags for " + std::to_string(channels_.size()) + " channels");
  }
  if (visible == visible_) return;
  visible_ = std::move(visible);
  invalidateBackground();
  if (focused_ != kNoFocus && !channelVisible(focused_)) showAllChannels();
  update();
  emit visibleChannelsChanged();
}

int TraceView::visibleChannelCount() const {
  return static_cast<int>(std::count(visible_.begin(), visible_.end(), true));
}

TraceView::GridSlots TraceView::gridSlots() const {
  const int n = channelCount();
  const int rows = (n + grid_columns_ - 1) / grid_columns_;
  std::vector<int> row_used(static_cast<std::size_t>(rows), 0);
  std::vector<int> column_used(static_cast<std::size_t>(grid_columns_), 0);
  for (int c = 0; c < n; ++c) {
    if (!channelVisible(c)) continue;
    row_used[static_cast<std::size_t>(c / grid_columns_)] = 1;
    column_used[static_cast<std::size_t>(c % grid_columns_)] = 1;
  }
  // Running counts turn "used" flags into compacted slot indices.
  const auto compact = [](std::vector<int>& used) {
    int next = 0;
    for (int& u : used) u = u ? next++ : -1;
    return next;
  };
  GridSlots grid;
  grid.rows = compact(row_used);
  grid.columns = compact(column_used);
  grid.row.assign(static_cast<std::size_t>(n), -1);
  grid.column.assign(static_cast<std::size_t>(n), -1);
  for (int c = 0; c < n; ++c) {
    if (!channelVisible(c)) continue;
    grid.row[static_cast<std::size_t>(c)] = row_used[static_cast<std::size_t>(c / grid_columns_)];
    grid.column[static_cast<std::size_t>(c)] =
        column_used[static_cast<std::size_t>(c % grid_columns_)];
  }
  return grid;
}

std::vector<QRect> TraceView::splitPlot(const QRect& plot, int gap_px) const {
  if (arrangement_ == TraceArrangement::Overlaid) return {plot};
  const int half = (plot.width() - gap_px) / 2;
  return {QRect(plot.left(), plot.top(), half, plot.height()),
          QRect(plot.right() + 1 - half, plot.top(), half, plot.height())};
}

std::vector<QRect> TraceView::cellPlotRects(int channel) const {
  const QRect cell = cellRect(channel);
  if (cell.isEmpty()) return {};
  return splitPlot(cellFrameRect(cell), kSideGapPx);
}

QRect TraceView::gridArea() const {
  return rect().adjusted(2, kLegendHeightPx, -2, -2);
}

QRect TraceView::focusPlotArea() const {
  return rect().adjusted(kFocusAxisLeftPx, kLegendHeightPx + kCellLabelHeightPx + 4, -12,
                         -kFocusAxisBottomPx);
}

QRect TraceView::cellRect(int channel) const {
  if (!channelVisible(channel)) return {};
  const GridSlots grid = gridSlots();
  const QRect area = gridArea();
  // Equal cells (the last pixels of the area stay spare): every multiple has the
  // same plot width, so one decimation pass serves them all.
  const int cell_w = area.width() / grid.columns;
  const int cell_h = area.height() / grid.rows;
  const auto c = static_cast<std::size_t>(channel);
  return QRect(area.left() + grid.column[c] * cell_w, area.top() + grid.row[c] * cell_h, cell_w,
               cell_h);
}

QRect TraceView::cellFrameRect(const QRect& cell) {
  return cell.adjusted(kCellMarginPx, kCellMarginPx + kCellLabelHeightPx, -kCellMarginPx,
                       -kCellMarginPx);
}

int TraceView::channelAt(QPoint pos) const {
  for (int c = 0; c < static_cast<int>(channels_.size()); ++c) {
    if (channelVisible(c) && cellRect(c).contains(pos)) return c;
  }
  return kNoFocus;
}

double TraceView::latestDiscrepancyRad(int channel) const {
  const SideBuffer& h = buffer(TraceSide::Human);
  const SideBuffer& r = buffer(TraceSide::Robot);
  if (channel < 0 || h.rows() == 0 || r.rows() == 0) return 0.0;
  const auto c = static_cast<std::size_t>(channel);
  if (c >= h.width || c >= r.width) return 0.0;
  const float hv = h.values[(h.t_ns.size() - 1) * h.width + c];
  const float rv = r.values[(r.t_ns.size() - 1) * r.width + c];
  return static_cast<double>(hv) - static_cast<double>(rv);
}

TraceView::Columns TraceView::gridColumns(TraceSide side, int columns) {
  GridColumns& g = grid_columns_cache_[static_cast<int>(side)];
  const SideBuffer& b = buffer(side);
  const auto n = static_cast<std::size_t>(std::max(0, columns));
  if (n == 0) {
    g.linear.clear();
    return {};
  }
  // Integer bucket width: the n columns span window_ns_ to within n ns.
  const std::int64_t bucket_ns =
      std::max<std::int64_t>(1, window_ns_ / static_cast<std::int64_t>(n));
  const std::int64_t last = bucket_of(now_ns_, bucket_ns);
  const bool rebuild = !g.valid || g.decimator.columnCount() != n ||
                       g.decimator.bucketNs() != bucket_ns ||
                       g.decimator.channels() != channels_.size() || g.generation != b.generation ||
                       last < g.decimator.lastBucket();
  if (rebuild) {
    g.decimator.reset(channels_.size(), n, bucket_ns, last);
    g.valid = true;
    g.generation = b.generation;
    g.fed_rows = b.erased + b.first_row;
  } else {
    g.decimator.advanceTo(last);
  }
  // Rows already folded in stay folded in; rows dropped from the buffer unfed
  // were out of the window. Rows stamped after the last bucket wait for it.
  const std::size_t from = static_cast<std::size_t>(
      std::max<std::uint64_t>(b.first_row, g.fed_rows >= b.erased ? g.fed_rows - b.erased : 0));
  if (from < b.t_ns.size() && b.width > 0) {
    const auto begin = b.t_ns.begin() + static_cast<std::ptrdiff_t>(from);
    const auto end = std::partition_point(
        begin, b.t_ns.end(), [&](std::int64_t t) { return bucket_of(t, bucket_ns) <= last; });
    const auto rows = static_cast<std::size_t>(end - begin);
    g.decimator.addRows(std::span<const std::int64_t>(&*begin, rows),
                        std::span<const float>(b.values.data() + from * b.width, rows * b.width),
                        b.width);
    g.fed_rows = b.erased + from + rows;
  }
  g.decimator.copyColumns(g.linear);
  return g.linear;
}

std::vector<DecimatedColumn> TraceView::decimateOne(TraceSide side, int channel,
                                                    int columns) const {
  const SideBuffer& b = buffer(side);
  const auto n = static_cast<std::size_t>(std::max(0, columns));
  if (b.rows() == 0 || static_cast<std::size_t>(channel) >= b.width || n == 0) {
    return std::vector<DecimatedColumn>(n);
  }
  const std::span<const std::int64_t> t(b.t_ns.data() + b.first_row, b.rows());
  const std::span<const float> v(b.values.data() + b.first_row * b.width, b.rows() * b.width);
  return decimate_min_max(t, v, b.width, static_cast<std::size_t>(channel), now_ns_ - window_ns_,
                          now_ns_, n);
}

TraceView::Range TraceView::fittedRange(int channel, Columns human, Columns robot) const {
  double lo = INFINITY;
  double hi = -INFINITY;
  for (const Columns side : {human, robot}) {
    for (const auto& c : side) {
      if (c.empty()) continue;
      lo = std::min(lo, static_cast<double>(c.min));
      hi = std::max(hi, static_cast<double>(c.max));
    }
  }
  const TraceChannel& ch = channels_[static_cast<std::size_t>(channel)];
  if (!std::isfinite(lo)) return {ch.lower, ch.upper};
  // A floor on the span keeps sensor noise from filling the whole plot.
  const double span = std::max(hi - lo, 0.1);
  const double mid = 0.5 * (lo + hi);
  return {mid - 0.6 * span, mid + 0.6 * span};
}

void TraceView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (focused_ == kNoFocus) {
    focusChannel(channelAt(event->position().toPoint()));
  } else {
    showAllChannels();
  }
  event->accept();
}

void TraceView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::BackButton && focused_ != kNoFocus) {
    showAllChannels();
    event->accept();
    return;
  }
  QWidget::mousePressEvent(event);
}

void TraceView::keyPressEvent(QKeyEvent* event) {
  if ((event->key() == Qt::Key_Escape || event->key() == Qt::Key_Back ||
       event->key() == Qt::Key_Backspace) &&
      focused_ != kNoFocus) {
    showAllChannels();
    event->accept();
    return;
  }
  QWidget::keyPressEvent(event);
}

void TraceView::changeEvent(QEvent* event) {
  if (event->type() == QEvent::PaletteChange || event->type() == QEvent::FontChange ||
      event->type() == QEvent::StyleChange) {
    invalidateBackground();
  }
  QWidget::changeEvent(event);
}

void TraceView::resizeEvent(QResizeEvent*) {
  const QSize hint = back_button_->sizeHint();
  back_button_->setGeometry(width() - hint.width() - 6, (kLegendHeightPx - hint.height()) / 2,
                            hint.width(), hint.height());
}

}  // namespace seedumi
