#include "widgets/eval/eval_matrix.hpp"

#include <QHeaderView>
#include <QTableWidget>

namespace seedumi {
namespace {

QString rate_text(const std::optional<double>& rate) {
  return rate ? QString::number(*rate, 'f', 2) : QStringLiteral("\u2013");
}

QTableWidgetItem* item(const QString& text, const QColor& background, const QString& tip = {}) {
  auto* it = new QTableWidgetItem(text);
  it->setTextAlignment(Qt::AlignCenter);
  it->setBackground(background);
  it->setForeground(QColor(20, 20, 20));
  it->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  if (!tip.isEmpty()) it->setToolTip(tip);
  return it;
}

// The mean of the rated cells among `cells`; nullopt when none is rated.
std::optional<double> mean_rate(const std::vector<const CellResult*>& cells) {
  double sum = 0.0;
  int n = 0;
  for (const CellResult* c : cells)
    if (c->rate) {
      sum += *c->rate;
      ++n;
    }
  if (n == 0) return std::nullopt;
  return sum / n;
}

}  // namespace

QString eval_cell_text(const CellResult& c) {
  QString done = QStringLiteral("%1/%2 done").arg(c.done).arg(c.planned);
  if (c.unlabelled > 0) done += QStringLiteral(", %1 unlabelled").arg(c.unlabelled);
  if (!c.rate) return done;
  return QStringLiteral("%1  [%2, %3]\n%4/%5 succeeded \u00B7 %6")
      .arg(rate_text(c.rate))
      .arg(c.interval.low, 0, 'f', 2)
      .arg(c.interval.high, 0, 'f', 2)
      .arg(c.successes)
      .arg(c.labelled())
      .arg(done);
}

QColor eval_rate_color(const std::optional<double>& rate) {
  if (!rate) return QColor(225, 225, 225);
  const double r = std::clamp(*rate, 0.0, 1.0);
  // Two segments, red -> amber -> green, kept light so the dark text stays legible.
  const QColor red(244, 160, 150), amber(250, 222, 140), green(160, 222, 160);
  const auto mix = [](const QColor& a, const QColor& b, double t) {
    return QColor(int(a.red() + (b.red() - a.red()) * t),
                  int(a.green() + (b.green() - a.green()) * t),
                  int(a.blue() + (b.blue() - a.blue()) * t));
  };
  return r < 0.5 ? mix(red, amber, r / 0.5) : mix(amber, green, (r - 0.5) / 0.5);
}

void fill_eval_matrix(QTableWidget& table, const EvalReport& report) {
  const int columns = int(report.backbones.size() * report.conditions.size());
  table.clear();
  table.setRowCount(int(report.tasks.size()) + 1);
  table.setColumnCount(columns + 1);
  QStringList headers;
  for (const std::string& backbone : report.backbones)
    for (const ExportCondition condition : report.conditions)
      headers << QStringLiteral("%1 \u00B7 %2")
                     .arg(QString::fromStdString(backbone),
                          QString::fromUtf8(export_condition_name(condition).data(),
                                            int(export_condition_name(condition).size())));
  headers << QObject::tr("task mean");
  table.setHorizontalHeaderLabels(headers);
  QStringList rows;
  for (const std::string& task : report.tasks) rows << QString::fromStdString(task);
  rows << QObject::tr("mean");
  table.setVerticalHeaderLabels(rows);

  std::vector<std::vector<const CellResult*>> by_column(static_cast<std::size_t>(columns));
  for (std::size_t t = 0; t < report.tasks.size(); ++t) {
    int col = 0;
    for (const std::string& backbone : report.backbones)
      for (const ExportCondition condition : report.conditions) {
        const CellResult& c = report.cell(report.tasks[t], backbone, condition);
        by_column[static_cast<std::size_t>(col)].push_back(&c);
        table.setItem(int(t), col++, item(eval_cell_text(c), eval_rate_color(c.rate)));
      }
    const auto mean = std::find_if(report.task_means.begin(), report.task_means.end(),
                                   [&](const ReportMean& m) { return m.name == report.tasks[t]; });
    const std::optional<double> rate = mean == report.task_means.end() ? std::nullopt : mean->rate;
    table.setItem(int(t), columns, item(rate_text(rate), eval_rate_color(rate)));
  }
  const int last = int(report.tasks.size());
  for (int col = 0; col < columns; ++col) {
    const std::optional<double> rate = mean_rate(by_column[static_cast<std::size_t>(col)]);
    table.setItem(last, col, item(rate_text(rate), eval_rate_color(rate)));
  }
  table.setItem(last, columns, item(QString(), QColor(240, 240, 240)));
  table.horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // Two lines a cell (rate and interval, then the counts): a fixed height, since sizing rows to
  // their contents measures them before the columns stretch and makes every row far too tall.
  table.verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  table.verticalHeader()->setDefaultSectionSize(table.fontMetrics().height() * 2 + 14);
  table.setWordWrap(true);
}

QString eval_lift_text(const EvalReport& report) {
  QStringList parts;
  for (const ReportLift& l : report.lifts) {
    const QString value = l.lift ? QStringLiteral("%1%2")
                                       .arg(*l.lift >= 0 ? "+" : "\u2212")
                                       .arg(std::abs(*l.lift), 0, 'f', 2)
                                 : QStringLiteral("\u2013");
    parts << QStringLiteral("%1/%2 %3")
                 .arg(QString::fromStdString(l.task), QString::fromStdString(l.backbone), value);
  }
  if (parts.isEmpty()) return {};
  return QObject::tr("P+ \u2212 P\u2212 lift: ") + parts.join(QStringLiteral(", "));
}

}  // namespace seedumi
