#pragma once
// One calibration report on screen: P−, P+, the polynomial and the baselines free space vs
// contact (bars), per joint (heatmap), per object under contact with P+/P− (table), and a
// summary that ends with the validation verdict Accept would record. The wizard's last page
// shows the run it just evaluated; the Mapping panel's Report… shows a stored mapping's report
// (read back from its JSON), so both read the same figures the same way.
#include <QWidget>

#include "core/calibration/calibration_types.hpp"

class QLabel;
class QTableWidget;

namespace seedumi {

class ErrorHeatmap;
class MetricBarChart;

class CalibrationReportView : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationReportView(QWidget* parent = nullptr);
  void showReport(const CalibrationReport& report);
  // Replaces the figures with a line of text (no report yet, or one that could not be read).
  void showMessage(const QString& text);
  // The verdict of the last report shown (Passed without P− and P+ to judge).
  bool passed() const { return passed_; }

  MetricBarChart* bars() const { return bars_; }
  ErrorHeatmap* heatmap() const { return heatmap_; }
  QTableWidget* objectTable() const { return objects_; }
  QLabel* summaryLabel() const { return summary_; }

 private:
  void showObjects(const CalibrationReport& report);
  void showSummary(const CalibrationReport& report);

  MetricBarChart* bars_ = nullptr;
  ErrorHeatmap* heatmap_ = nullptr;
  QTableWidget* objects_ = nullptr;
  QLabel* summary_ = nullptr;
  bool passed_ = true;
};

}  // namespace seedumi
