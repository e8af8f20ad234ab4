#pragma once
// Human-side (blue) and robot-side (orange) traces of every joint, as a grid
// of small multiples or one focused joint, over a live window that scrolls
// with the source's clock. The shaded band between the two traces is the
// discrepancy the paired mapping has to close. Drawn with QPainter from
// first/min/max/last columns (trace_decimation.hpp), so spikes survive.
// The two sides are overlaid in one plot or drawn side by side; any subset of
// channels can be shown (TraceViewToolbar offers fingers and joints).
// Painting lives in trace_view_paint.cpp.
#include <cstdint>
#include <span>
#include <vector>

#include <QImage>
#include <QWidget>

#include "widgets/trace_decimation.hpp"
#include "widgets/trace_source.hpp"

class QToolButton;

namespace seedumi {

// Overlaid: both sides in one plot with the discrepancy band between them.
// SideBySide: the human plot left of the robot plot, same range, no band.
enum class TraceArrangement : std::uint8_t { Overlaid = 0, SideBySide };

class TraceView : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::int64_t kDefaultWindowNs = 10'000'000'000;
  static constexpr int kNoFocus = -1;

  // grid_columns: multiples per row (4 for the hand: one finger per row).
  TraceView(std::vector<TraceChannel> channels, int grid_columns, QWidget* parent = nullptr);

  // The source is not owned and must outlive the view (or be replaced first).
  void setSource(const TraceSource* source);
  void setWindowNs(std::int64_t window_ns);
  std::int64_t windowNs() const { return window_ns_; }

  // Pulls the samples that arrived since the last refresh and repaints.
  void refresh();

  int focusedChannel() const { return focused_; }
  // kNoFocus, out of range or a hidden channel: back to the grid.
  void focusChannel(int channel);
  void showAllChannels() { focusChannel(kNoFocus); }

  TraceArrangement arrangement() const { return arrangement_; }
  void setArrangement(TraceArrangement arrangement);

  int channelCount() const { return static_cast<int>(channels_.size()); }
  const TraceChannel& channel(int channel) const {
    return channels_[static_cast<std::size_t>(channel)];
  }
  int gridColumns() const { return grid_columns_; }
  // Hidden channels leave the grid; grid rows and columns with no shown channel
  // collapse, so the rest keep their row (finger) and column (joint) and grow.
  bool channelVisible(int channel) const;
  void setChannelVisible(int channel, bool visible);
  const std::vector<bool>& visibleChannels() const { return visible_; }
  // One flag per channel; std::invalid_argument when the size is not channelCount().
  void setVisibleChannels(std::vector<bool> visible);
  int visibleChannelCount() const;

  // Where channel `channel` is drawn in grid mode (empty rect when out of range
  // or hidden); channelAt is its inverse (kNoFocus outside every multiple).
  QRect cellRect(int channel) const;
  int channelAt(QPoint pos) const;
  // The plots inside a grid cell: one when overlaid, human then robot side by side.
  std::vector<QRect> cellPlotRects(int channel) const;

  // Latest human-minus-robot difference of a channel (0 without data on both sides).
  double latestDiscrepancyRad(int channel) const;

  QSize sizeHint() const override { return {900, 640}; }
  QSize minimumSizeHint() const override { return {360, 300}; }

 signals:
  void focusChanged(int channel);
  void arrangementChanged(seedumi::TraceArrangement arrangement);
  void visibleChannelsChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  // Samples of one side kept locally, so each refresh copies only what is new.
  struct SideBuffer {
    std::size_t width = 0;
    std::size_t first_row = 0;  // rows before it are out of the window, awaiting compaction
    // Row numbers that survive compaction: row i of t_ns is row (erased + i) of
    // the stream, until the stream starts over (generation changes).
    std::uint64_t erased = 0;
    std::uint64_t generation = 0;
    std::vector<std::int64_t> t_ns;
    std::vector<float> values;
    std::size_t rows() const { return t_ns.size() - first_row; }
    void append(const TraceSamples& samples);
    void drop_before(std::int64_t t_ns_min);
  };
  struct Range {
    double lower;
    double upper;
  };

  static constexpr int kLegendHeightPx = 26;
  static constexpr int kCellMarginPx = 3;
  static constexpr int kCellLabelHeightPx = 15;
  static constexpr int kSideGapPx = 4;        // between a cell's human and robot plot
  static constexpr int kFocusSideGapPx = 28;  // room for the time labels between them
  static constexpr int kFocusAxisLeftPx = 58;
  static constexpr int kFocusAxisBottomPx = 26;

  // Grid slots of the shown channels: row and column per channel (-1 hidden).
  struct GridSlots {
    std::vector<int> row;
    std::vector<int> column;
    int rows = 0;
    int columns = 0;
  };
  GridSlots gridSlots() const;
  QRect gridArea() const;
  QRect focusPlotArea() const;
  // The two halves of `plot` when side by side, `plot` itself when overlaid.
  std::vector<QRect> splitPlot(const QRect& plot, int gap_px) const;
  // Focus mode: value grid lines and time ticks (seconds before now) of one plot.
  void paintAxes(QPainter& p, const QRect& plot, Range range) const;
  void paintLegend(QPainter& p, const QRect& area) const;
  using Columns = std::span<const DecimatedColumn>;
  // The framed plot of a grid cell, below its label.
  static QRect cellFrameRect(const QRect& cell);
  // The grid's still parts (legend, labels, plot frames, zero lines) drawn once
  // into background_ and reused until the size, layout or data presence
  // changes: text and dashed lines are most of a repaint's cost otherwise.
  void ensureGridBackground(bool has_data);
  void invalidateBackground() { background_valid_ = false; }
  void paintCellBackground(QPainter& p, int channel, const QRect& cell, bool has_data) const;
  // What changes every frame: the latest discrepancy and the traces.
  void paintCell(QPainter& p, int channel, const QRect& cell, Columns human, Columns robot) const;
  void paintFocus(QPainter& p) const;
  // Draws into `plot`, one pixel column per decimated column, the sides given
  // (an empty span is not drawn) and, when both are, the band between them.
  void paintTraces(QPainter& p, const QRect& plot, Range range, double pen_width, Columns human,
                   Columns robot) const;
  Range fittedRange(int channel, Columns human, Columns robot) const;
  // The grid's columns of one side, kept between frames: time buckets of
  // window / columns, so a frame folds in only the rows that arrived since the
  // last and forgets the buckets that left; everything is recomputed only when
  // the column count, the window or the stream changes.
  struct GridColumns {
    BucketDecimator decimator;
    bool valid = false;
    std::uint64_t generation = 0;
    std::uint64_t fed_rows = 0;           // stream row number up to which rows are folded in
    std::vector<DecimatedColumn> linear;  // channel-major, oldest first, for painting
  };
  // Brings the side's grid columns to now_ns_ at `columns` columns and returns
  // them channel-major (channels_.size() * columns).
  Columns gridColumns(TraceSide side, int columns);
  std::vector<DecimatedColumn> decimateOne(TraceSide side, int channel, int columns) const;
  const SideBuffer& buffer(TraceSide side) const { return buffers_[static_cast<int>(side)]; }

  std::vector<TraceChannel> channels_;
  int grid_columns_;
  const TraceSource* source_ = nullptr;
  std::int64_t window_ns_ = kDefaultWindowNs;
  std::int64_t now_ns_ = 0;
  SideBuffer buffers_[2];
  GridColumns grid_columns_cache_[2];
  // Reused between frames by paintTraces, so a repaint allocates nothing.
  mutable std::vector<QPoint> scratch_points_;
  mutable std::vector<QPoint> scratch_bottom_;
  mutable std::vector<int> scratch_runs_;
  int focused_ = kNoFocus;
  TraceArrangement arrangement_ = TraceArrangement::Overlaid;
  std::vector<bool> visible_;
  QToolButton* back_button_ = nullptr;
  QImage background_;
  bool background_valid_ = false;
  bool background_has_data_ = false;
};

}  // namespace seedumi
