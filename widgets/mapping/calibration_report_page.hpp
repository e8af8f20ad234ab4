#pragma once
// The wizard's last page: scores P−, P+ and the polynomial baseline on the
// held-out grasps (a stage of its own, with progress), then shows them free
// space vs contact, per joint (heatmap) and per object, and asks to accept or
// reject the new mapping. Finish applies the choice.
#include "widgets/mapping/calibration_pages.hpp"

class QRadioButton;

namespace seedumi {

class CalibrationReportView;
class ErrorHeatmap;
class MetricBarChart;

class ReportPage : public StagePage {
  Q_OBJECT
 public:
  explicit ReportPage(CalibrationWizard& wizard);
  bool isComplete() const override;  // evaluated, and accept or reject chosen
  bool validatePage() override;      // Finish: applies the decision
  QRadioButton* acceptButton() const { return accept_; }
  QLabel* summaryLabel() const;
  QRadioButton* rejectButton() const { return reject_; }
  MetricBarChart* bars() const;
  ErrorHeatmap* heatmap() const;
  QTableWidget* objectTable() const;
  CalibrationReportView* view() const { return view_; }
  // Fills the views from a report (public so a screenshot can be made from a saved report).
  void showReport(const CalibrationReport& report);

 protected:
  std::vector<CalibrationStep> steps() const override { return {CalibrationStep::Evaluate}; }
  void onStarted() override;
  void onProgress(const CalibrationProgress& p) override;
  void onDone() override;

 private:
  CalibrationReportView* view_ = nullptr;
  QRadioButton* accept_ = nullptr;
  QRadioButton* reject_ = nullptr;
};

}  // namespace seedumi
