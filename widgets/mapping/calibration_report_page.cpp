#include "widgets/mapping/calibration_report_page.hpp"

#include <QButtonGroup>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QRadioButton>

#include "widgets/mapping/calibration_report_view.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

namespace seedumi {

ReportPage::ReportPage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::Report, tr("Report"),
                tr("P\u2212 (f\u03B80), P+ (fine-tuned) and the polynomial baseline replayed for "
                   "held-out grasps, scored by robot-vs-human encoder RMSE.")) {
  setFinalPage(true);
  view_ = new CalibrationReportView(this);
  body()->addWidget(view_, 1);

  accept_ = new QRadioButton(tr("Accept: write P+ and make it the rig's active mapping"), this);
  accept_->setObjectName("accept_mapping");
  reject_ = new QRadioButton(tr("Reject: keep the current mapping, write nothing"), this);
  reject_->setObjectName("reject_mapping");
  auto* group = new QButtonGroup(this);
  group->addButton(accept_);
  group->addButton(reject_);
  auto* row = new QHBoxLayout;
  row->addWidget(accept_);
  row->addWidget(reject_);
  row->addStretch(1);
  body()->addLayout(row);
  connect(accept_, &QRadioButton::toggled, this, &QWizardPage::completeChanged);
  connect(reject_, &QRadioButton::toggled, this, &QWizardPage::completeChanged);
}

MetricBarChart* ReportPage::bars() const {
  return view_->bars();
}
ErrorHeatmap* ReportPage::heatmap() const {
  return view_->heatmap();
}
QTableWidget* ReportPage::objectTable() const {
  return view_->objectTable();
}
QLabel* ReportPage::summaryLabel() const {
  return view_->summaryLabel();
}

bool ReportPage::isComplete() const {
  return StagePage::isComplete() && (accept_->isChecked() || reject_->isChecked());
}

bool ReportPage::validatePage() {
  const auto problem = wizard_.decide(accept_->isChecked() ? CalibrationDecision::Accepted
                                                           : CalibrationDecision::Rejected);
  if (problem) {
    QMessageBox::warning(this, tr("Accept the mapping"), *problem);
    return false;
  }
  return true;
}

void ReportPage::onStarted() {
  view_->showMessage(tr("Replaying the held-out grasps through each mapping\u2026"));
}

void ReportPage::onProgress(const CalibrationProgress&) {}

void ReportPage::onDone() {
  showReport(wizard_.backend().report());
  const CalibrationReport& r = wizard_.backend().report();
  setStatus(tr("Judged on %1 validation grasps; %2 test grasps scored once (calibrate all --json "
               "reports them)")
                .arg(r.heldout_seeds.size())
                .arg(r.test_seeds.size()));
}

void ReportPage::showReport(const CalibrationReport& r) {
  view_->showReport(r);
  if (view_->passed()) {
    accept_->setText(tr("Accept: write P+ and make it the rig's active mapping"));
  } else {
    view_->summaryLabel()->setText(view_->summaryLabel()->text() +
                                   tr(" It will not be activated."));
    accept_->setText(tr("Store P+ as rejected (failed validation; the active mapping stays)"));
  }
}

}  // namespace seedumi
