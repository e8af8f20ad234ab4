#include "widgets/mapping/calibration_report_view.hpp"

#include <cmath>
#include <limits>

#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/calibration/mapping_verdict.hpp"
#include "widgets/mapping/calibration_plots.hpp"

namespace seedumi {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double rmse_or_nan(const TrackingErrorStats& s) {
  return s.overall_samples > 0 ? s.overall_rmse_rad : kNaN;
}

double joint_rmse_or_nan(const TrackingErrorStats& s, std::size_t j) {
  return s.samples[j] > 0 ? s.rmse_rad[j] : kNaN;
}

const TrackingMetrics* object_metrics(const MappingEvaluation* m, const std::string& object) {
  if (m == nullptr) return nullptr;
  const auto it = m->per_object.find(object);
  return it == m->per_object.end() ? nullptr : &it->second;
}

QString rad_text(const TrackingMetrics* m) {
  return m != nullptr && m->contact.overall_samples > 0
             ? QString::number(m->contact.overall_rmse_rad, 'f', 4)
             : QStringLiteral("\u2013");
}

}  // namespace

CalibrationReportView::CalibrationReportView(QWidget* parent) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  bars_ = new MetricBarChart(tr("Held-out tracking RMSE"), this);
  heatmap_ = new ErrorHeatmap(tr("Per-joint RMSE (rad)"), this);
  objects_ = new QTableWidget(0, 5, this);
  objects_->setObjectName("per_object");
  objects_->setHorizontalHeaderLabels({tr("Object"), tr("P\u2212 contact"), tr("P+ contact"),
                                       tr("P+ / P\u2212"), tr("polynomial contact")});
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
}

void CalibrationReportView::showMessage(const QString& text) {
  bars_->setData({}, {}, {});
  heatmap_->setData({}, {}, {});
  objects_->setRowCount(0);
  summary_->setText(text);
  passed_ = true;
}

void CalibrationReportView::showReport(const CalibrationReport& r) {
  // The bars and the heatmap keep to the three mappings the wizard decides between (the
  // baselines' six more bars and twelve columns would not fit; the summary quotes them).
  std::vector<const MappingEvaluation*> shown;
  for (const char* name : {"p_minus", "p_plus", "polynomial"})
    if (const MappingEvaluation* m = find_evaluation(r, name)) shown.push_back(m);
  QStringList names;
  std::vector<std::vector<double>> bars(3);
  for (const MappingEvaluation* m : shown) {
    names << QString::fromStdString(m->name);  // the chart labels and colours them
    bars[0].push_back(rmse_or_nan(m->overall.free_space));
    bars[1].push_back(rmse_or_nan(m->overall.contact));
    bars[2].push_back(rmse_or_nan(m->overall.all));
  }
  bars_->setData({tr("free space"), tr("contact"), tr("all")}, names, bars);

  QStringList rows, columns;
  for (const JointInfo& j : HandLayout::wuji().joints())
    rows << QString::fromUtf8(j.name.data(), int(j.name.size()));
  for (const MappingEvaluation* m : shown) {
    // "poly": the full word does not fit a column header.
    const QString label =
        m->name == "polynomial" ? tr("poly") : mapping_label(QString::fromStdString(m->name));
    columns << tr("%1 free").arg(label) << tr("%1 contact").arg(label);
  }
  std::vector<std::vector<double>> cells(kJointCount);
  for (std::size_t j = 0; j < kJointCount; ++j)
    for (const MappingEvaluation* m : shown) {
      cells[j].push_back(joint_rmse_or_nan(m->overall.free_space, j));
      cells[j].push_back(joint_rmse_or_nan(m->overall.contact, j));
    }
  heatmap_->setData(rows, columns, cells);
  showObjects(r);
  showSummary(r);
}

void CalibrationReportView::showObjects(const CalibrationReport& r) {
  const MappingEvaluation* minus = find_evaluation(r, "p_minus");
  const MappingEvaluation* plus = find_evaluation(r, "p_plus");
  const MappingEvaluation* poly = find_evaluation(r, "polynomial");
  objects_->setRowCount(0);
  for (const std::string& object : r.objects) {
    const int row = objects_->rowCount();
    objects_->insertRow(row);
    bool unseen = false;
    for (const std::string& o : r.options.unseen_objects) unseen = unseen || o == object;
    objects_->setItem(row, 0,
                      new QTableWidgetItem(QString::fromStdString(object) +
                                           (unseen ? tr(" (unseen)") : QString())));
    const TrackingMetrics* a = object_metrics(minus, object);
    const TrackingMetrics* b = object_metrics(plus, object);
    objects_->setItem(row, 1, new QTableWidgetItem(rad_text(a)));
    objects_->setItem(row, 2, new QTableWidgetItem(rad_text(b)));
    QString ratio = QStringLiteral("\u2013");
    if (a != nullptr && b != nullptr && a->contact.overall_rmse_rad > 0)
      ratio = QString::number(b->contact.overall_rmse_rad / a->contact.overall_rmse_rad, 'f', 2);
    auto* ratio_item = new QTableWidgetItem(ratio);
    // The verdict refuses a P+ worse than P− on any object: say which at a glance.
    if (a != nullptr && b != nullptr && b->contact.overall_rmse_rad > a->contact.overall_rmse_rad)
      ratio_item->setForeground(QColor(180, 30, 30));
    objects_->setItem(row, 3, ratio_item);
    objects_->setItem(row, 4, new QTableWidgetItem(rad_text(object_metrics(poly, object))));
  }
}

void CalibrationReportView::showSummary(const CalibrationReport& r) {
  const MappingEvaluation* minus = find_evaluation(r, "p_minus");
  const MappingEvaluation* plus = find_evaluation(r, "p_plus");
  passed_ = true;
  if (minus == nullptr || plus == nullptr) {
    summary_->setText(tr("This report has no P\u2212 and P+ evaluation to compare."));
    return;
  }
  const double a = minus->overall.contact.overall_rmse_rad;
  const double b = plus->overall.contact.overall_rmse_rad;
  QString text =
      tr("In contact P+ tracks with %1 rad RMSE against P\u2212's %2 rad (%3); in free space "
         "%4 vs %5 rad. %6 round(s), %7 paired rows, %8 held-out grasps.")
          .arg(b, 0, 'f', 4)
          .arg(a, 0, 'f', 4)
          .arg(a > 0 ? tr("%1 % %2")
                           .arg(std::abs(100.0 * (a - b) / a), 0, 'f', 0)
                           .arg(b <= a ? tr("better") : tr("worse"))
                     : QString())
          .arg(plus->overall.free_space.overall_rmse_rad, 0, 'f', 4)
          .arg(minus->overall.free_space.overall_rmse_rad, 0, 'f', 4)
          .arg(r.rounds.size())
          .arg(r.paired_rows)
          .arg(r.heldout_seeds.size());
  QStringList baselines;
  for (const MappingEvaluation& m : r.mappings) {
    if (m.name == "p_minus" || m.name == "p_plus" || m.name == "polynomial") continue;
    baselines << tr("%1 %2")
                     .arg(mapping_label(QString::fromStdString(m.name)))
                     .arg(m.overall.contact.overall_rmse_rad, 0, 'f', 4);
  }
  if (!baselines.isEmpty())
    text += tr("\nBaselines under contact: %1 rad.").arg(baselines.join(QStringLiteral(", ")));
  // The verdict before the choice, so Accept never surprises: a failed P+ is only stored.
  // Per calibration object as well as overall, as Accept judges it (judge_report).
  const MappingVerdict verdict = judge_fine_tuned(*minus, *plus);
  passed_ = verdict.passed();
  if (passed_)
    text += tr("\nValidation: passed.");
  else
    text += tr("\nValidation FAILED: %1.").arg(QString::fromStdString(verdict.why));
  summary_->setText(text);
}

}  // namespace seedumi
