#pragma once
// Small QPainter plots for the calibration wizard and the Mapping panel. Each
// takes plain numbers (no session, no catalog), so a test or a screenshot can
// feed it directly.
#include <array>
#include <cstddef>
#include <deque>
#include <vector>

#include <QColor>
#include <QString>
#include <QStringList>
#include <QWidget>

#include "core/hand/hand_layout.hpp"

namespace seedumi {

// One colour per mapping, the same in every plot: P+ the robot's orange (the mapping the robot
// will run), P− a pale orange, the polynomial baseline grey.
QColor mapping_colour(const QString& name);
QString mapping_label(const QString& name);  // "p_minus" -> "P\u2212"

struct PlotSeries {
  QString name;
  QColor colour;
  std::vector<double> values;  // one per x step (epoch); NaN: a gap
  Qt::PenStyle style = Qt::SolidLine;
};

// Loss per epoch: several series on one log-scaled axis (positive values) with a legend.
class LossCurvePlot : public QWidget {
  Q_OBJECT
 public:
  explicit LossCurvePlot(QString title, QWidget* parent = nullptr);
  void setSeries(std::vector<PlotSeries> series);
  const std::vector<PlotSeries>& series() const { return series_; }
  QSize sizeHint() const override { return {420, 200}; }
  QSize minimumSizeHint() const override { return {200, 120}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  std::vector<PlotSeries> series_;
};

// Babbling: command and robot encoder over time for a few joints, one row each.
class CommandTracePlot : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::size_t kMaxPoints = 4000;
  CommandTracePlot(std::vector<std::size_t> joints, QWidget* parent = nullptr);
  void clear();
  void append(double t_s, const JointVector& command_rad, const JointVector& encoder_rad);
  std::size_t points() const { return t_s_.size(); }
  QSize sizeHint() const override { return {520, 260}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<std::size_t> joints_;
  std::deque<double> t_s_;
  std::deque<JointVector> command_rad_, encoder_rad_;
};

// Grouped bars: one group per condition (free space, contact, all), one bar per mapping.
class MetricBarChart : public QWidget {
  Q_OBJECT
 public:
  explicit MetricBarChart(QString title, QWidget* parent = nullptr);
  // values[group][bar]; bars named and coloured by mapping name.
  void setData(QStringList groups, QStringList mappings, std::vector<std::vector<double>> values);
  QSize sizeHint() const override { return {420, 220}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  QStringList groups_, mappings_;
  std::vector<std::vector<double>> values_;
};

// Rows (joints) x columns (mappings / conditions), a sequential colour scale with its legend.
class ErrorHeatmap : public QWidget {
  Q_OBJECT
 public:
  explicit ErrorHeatmap(QString title, QWidget* parent = nullptr);
  // values[row][column] in rad (NaN: no data, drawn hatched).
  void setData(QStringList rows, QStringList columns, std::vector<std::vector<double>> values);
  double maxValue() const { return max_; }
  // The scale's colour for a value (0 .. maxValue()), for the legend and tests.
  static QColor colourFor(double fraction);
  QSize sizeHint() const override { return {460, 420}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  QStringList rows_, columns_;
  std::vector<std::vector<double>> values_;
  double max_ = 0.0;
};

// |human - robot| RMS over time of one human episode against each of its replays.
struct DiscrepancyLine {
  QString name;  // e.g. "ep-… (map-…)"
  double bin_s = 0.1;
  std::vector<double> rms_rad;  // per bin; NaN: no pair in the bin
  double overall_rms_rad = 0.0;
};

class ReplayDiscrepancyPlot : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayDiscrepancyPlot(QWidget* parent = nullptr);
  void setLines(std::vector<DiscrepancyLine> lines, QString caption);
  void clearLines(QString why);
  std::size_t lineCount() const { return lines_.size(); }
  QString caption() const { return caption_; }
  QSize sizeHint() const override { return {520, 180}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<DiscrepancyLine> lines_;
  QString caption_;
};

}  // namespace seedumi
