#include "widgets/mapping/calibration_report_page.hpp"

#include <cmath>
#include <limits>

#include <QButtonGroup>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QRadioButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/calibration/mapping_verdict.hpp"
#include "widgets/mapping/calibration_plots.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

namespace seedumi {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double rmse_or_nan(const TrackingErrorStats& s) {
  return s.overall_samples > 0 ? s.overall_rmse_rad : kNaN;
}

double joint_rmse_or_nan(const TrackingErrorStats& s, std::size_t j) {
  return s.samples[j] > 0 ? s.rmse_rad[j] : kNaN;
}

}  // namespace

ReportPage::ReportPage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::Report, tr("Report"),
                tr("P\u2212 (f\u03B80), P+ (fine-tuned) and the polynomial baseline replayed for "
                   "held-out grasps, scored by robot-vs-human encoder RMSE.")) {
  setFinalPage(true);
  auto* grid = new QGridLayout;
  bars_ = new MetricBarChart(tr("Held-out tracking RMSE"), this);
  heatmap_ = new ErrorHeatmap(tr("Per-joint RMSE (rad)"), this);
  objects_ = new QTableWidget(0, 4, this);
  objects_->setObjectName("per_object");
  objects_->setHorizontalHeaderLabels({tr("Object"), tr("P\u2212"), tr("P+"), tr("polynomial")});
  objects_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  objects_->verticalHeader()->hide();
  objects_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  summary_ = new QLabel(this);
  summary_->setObjectName("report_summary");
  summary_->setWordWrap(true);
  auto* left = new QVBoxLayout;
  left->addWidget(bars_, 3);
  left->addWidget(objects_, 2);
  left->addWidget(summary_);
  grid->addLayout(left, 0, 0);
  grid->addWidget(heatmap_, 0, 1);
  grid->setColumnStretch(0, 5);
  grid->setColumnStretch(1, 4);
  body()->addLayout(grid, 1);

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
  summary_->setText(tr("Replaying the held-out grasps through each mapping\u2026"));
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
  QStringList names;
  for (const auto& m : r.mappings) names << QString::fromStdString(m.name);
  std::vector<std::vector<double>> bars(3);
  for (const auto& m : r.mappings) {
    bars[0].push_back(rmse_or_nan(m.overall.free_space));
    bars[1].push_back(rmse_or_nan(m.overall.contact));
    bars[2].push_back(rmse_or_nan(m.overall.all));
  }
  bars_->setData({tr("free space"), tr("contact"), tr("all")}, names, bars);

  QStringList rows, columns;
  for (const JointInfo& j : HandLayout::wuji().joints())
    rows << QString::fromUtf8(j.name.data(), int(j.name.size()));
  for (const auto& m : r.mappings) {
    // "poly": the full word does not fit a column header.
    const QString label =
        m.name == "polynomial" ? tr("poly") : mapping_label(QString::fromStdString(m.name));
    columns << tr("%1 free").arg(label) << tr("%1 contact").arg(label);
  }
  std::vector<std::vector<double>> cells(kJointCount);
  for (std::size_t j = 0; j < kJointCount; ++j)
    for (const auto& m : r.mappings) {
      cells[j].push_back(joint_rmse_or_nan(m.overall.free_space, j));
      cells[j].push_back(joint_rmse_or_nan(m.overall.contact, j));
    }
  heatmap_->setData(rows, columns, cells);

  objects_->setRowCount(0);
  for (const std::string& object : r.objects) {
    const int row = objects_->rowCount();
    objects_->insertRow(row);
    bool unseen = false;
    for (const std::string& o : r.options.unseen_objects) unseen = unseen || o == object;
    objects_->setItem(row, 0,
                      new QTableWidgetItem(QString::fromStdString(object) +
                                           (unseen ? tr(" (unseen)") : QString())));
    const std::array<const char*, 3> order{"p_minus", "p_plus", "polynomial"};
    for (std::size_t c = 0; c < order.size(); ++c) {
      QString text = QStringLiteral("\u2013");
      for (const auto& m : r.mappings) {
        if (m.name != order[c]) continue;
        const auto it = m.per_object.find(object);
        if (it != m.per_object.end())
          text = QString::number(it->second.all.overall_rmse_rad, 'f', 4);
      }
      objects_->setItem(row, int(c) + 1, new QTableWidgetItem(text));
    }
  }
  const MappingEvaluation* minus = find_evaluation(r, "p_minus");
  const MappingEvaluation* plus = find_evaluation(r, "p_plus");
  if (minus != nullptr && plus != nullptr) {
    const double a = minus->overall.contact.overall_rmse_rad,
                 b = plus->overall.contact.overall_rmse_rad;
    summary_->setText(
        tr("In contact P+ tracks with %1 rad RMSE against P\u2212's %2 rad (%3); in free space "
           "%4 vs %5 rad. %6 round(s), %7 paired rows.")
            .arg(b, 0, 'f', 4)
            .arg(a, 0, 'f', 4)
            .arg(a > 0 ? tr("%1 % %2")
                             .arg(std::abs(100.0 * (a - b) / a), 0, 'f', 0)
                             .arg(b <= a ? tr("better") : tr("worse"))
                       : QString())
            .arg(plus->overall.free_space.overall_rmse_rad, 0, 'f', 4)
            .arg(minus->overall.free_space.overall_rmse_rad, 0, 'f', 4)
            .arg(r.rounds.size())
            .arg(r.paired_rows));
  }
  if (minus == nullptr || plus == nullptr) return;
  // The verdict before the choice, so Accept never surprises: a failed P+ is only stored.
  // Per calibration object as well as overall, as Accept judges it (judge_report).
  const MappingVerdict verdict = judge_fine_tuned(*minus, *plus);
  if (verdict.passed()) {
    summary_->setText(summary_->text() + tr("\nValidation: passed."));
    accept_->setText(tr("Accept: write P+ and make it the rig's active mapping"));
  } else {
    summary_->setText(summary_->text() + tr("\nValidation FAILED: %1. It will not be activated.")
                                             .arg(QString::fromStdString(verdict.why)));
    accept_->setText(tr("Store P+ as rejected (failed validation; the active mapping stays)"));
  }
}

}  // namespace seedumi
