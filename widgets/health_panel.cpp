#include "widgets/health_panel.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "widgets/health_format.hpp"

namespace seedumi {

HealthPanel::HealthPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);

  banner_ = new QLabel(this);
  banner_->setWordWrap(true);
  banner_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  banner_->setStyleSheet(
      QStringLiteral("QLabel { background: #b71c1c; color: white; font-weight: bold; padding: 6px; "
                     "border-radius: 3px; }"));
  banner_->hide();
  layout->addWidget(banner_);

  status_ = new QLabel(this);
  layout->addWidget(status_);

  teleop_ = new QLabel(this);
  teleop_->setObjectName(QStringLiteral("teleopHealth"));
  teleop_->setTextFormat(Qt::PlainText);
  teleop_->setWordWrap(true);
  teleop_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  teleop_->setToolTip(
      tr("Teleoperation latency (docs/TELEOP.md): human sample -> hand command issued, command "
         "-> robot encoder response, and what the studio adds beyond the mapping's inference "
         "(goal: <= 2 ms p99)."));
  teleop_->hide();
  layout->addWidget(teleop_);

  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setHorizontalHeaderLabels({tr("Stream"), tr("Rate / nominal"), tr("Received"),
                                     tr("Written"), tr("Dropped"), tr("Queue"), tr("Last sample")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->setFocusPolicy(Qt::NoFocus);
  table_->setAlternatingRowColors(false);
  table_->setWordWrap(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(Stream, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(LastSample, QHeaderView::ResizeToContents);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->setToolTip(tr("Rows turn amber above 1 % dropped samples and red above 5 %."));
  layout->addWidget(table_, 1);
  setHealth({});
}

void HealthPanel::setHealth(const HealthSnapshot& health) {
  if (health.recorder_error.isEmpty()) {
    banner_->hide();
  } else {
    banner_->setText(tr("Recorder stopped: %1").arg(health.recorder_error));
    banner_->show();
  }
  status_->setText(health.recording
                       ? tr("Recording \u2014 counts are for the episode in progress.")
                       : tr("Not recording \u2014 live view; counts since the rig started."));

  if (!health.teleop) {
    teleop_->hide();
  } else {
    const TeleopHealth& t = *health.teleop;
    const auto fig = [](const TeleopLatencyFigure& f) {
      return f.count == 0
                 ? tr("no samples yet")
                 : tr("p50 %1 ms  p99 %2 ms").arg(f.p50_ms, 0, 'f', 2).arg(f.p99_ms, 0, 'f', 2);
    };
    teleop_->setText(
        tr("Teleoperation: %1 \u2014 %2\n"
           "sample\u2192command  %3\n"
           "command\u2192response  %4\n"
           "studio added  p99 %5 ms (goal \u2264 2 ms)\n"
           "stream losses %6, resumes %7\n"
           "guard: clamped %8, step-limited %9, holds %10, faults %11, e-stops %12")
            .arg(t.state, t.mapping, fig(t.sample_to_command), fig(t.command_to_response))
            .arg(t.studio_added.count == 0 ? QStringLiteral("\u2014")
                                           : QString::number(t.studio_added.p99_ms, 'f', 2))
            .arg(t.stream_losses)
            .arg(t.resumes)
            .arg(t.guard_clamped)
            .arg(t.guard_step_limited)
            .arg(t.guard_holds)
            .arg(t.guard_faults)
            .arg(t.guard_estops) +
        (t.guard_text.isEmpty() ? QString() : QStringLiteral("\n") + t.guard_text));
    const QString background = t.level == HealthRowLevel::Error     ? errorColor().name()
                               : t.level == HealthRowLevel::Warning ? warningColor().name()
                                                                    : QStringLiteral("#e8f5e9");
    teleop_->setStyleSheet(QStringLiteral("QLabel { background: %1; padding: 4px; "
                                          "border-radius: 3px; font-family: monospace; }")
                               .arg(background));
    teleop_->show();
  }

  const int rows = static_cast<int>(health.rows.size());
  if (table_->rowCount() != rows) {
    table_->setRowCount(rows);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < ColumnCount; ++c) {
        auto* item = new QTableWidgetItem;
        item->setTextAlignment(c == Stream ? Qt::AlignLeft | Qt::AlignVCenter
                                           : Qt::AlignRight | Qt::AlignVCenter);
        table_->setItem(r, c, item);
      }
    }
  }
  for (int r = 0; r < rows; ++r) {
    const HealthRow& h = health.rows[static_cast<std::size_t>(r)];
    const bool continuous = h.nominal_rate_hz > 0.0;
    const bool stale = continuous && h.last_sample_age_ns > kStaleAfterNs;
    const bool never = continuous && h.last_sample_age_ns < 0;
    const QString dash = QStringLiteral("\u2014");
    table_->item(r, Stream)->setText(h.name);
    table_->item(r, Rate)->setText(rate_text(h.rate_hz, h.nominal_rate_hz));
    table_->item(r, Received)->setText(QString::number(h.received));
    table_->item(r, Written)->setText(health.recording ? QString::number(h.written) : dash);
    table_->item(r, Dropped)
        ->setText(health.recording ? dropped_text(h.dropped, h.drop_fraction) : dash);
    table_->item(r, Queue)->setText(
        h.queue_capacity > 0 ? QStringLiteral("%1 / %2").arg(h.queue_depth).arg(h.queue_capacity)
                             : dash);
    QTableWidgetItem* age = table_->item(r, LastSample);
    age->setText(stale   ? no_data_for_text(h.last_sample_age_ns)
                 : never ? tr("no data yet")
                         : age_text(h.last_sample_age_ns));
    QFont age_font = table_->font();
    age_font.setBold(stale || never);
    age->setFont(age_font);
    age->setForeground(stale || never ? QBrush(staleColor()) : QBrush());

    const QBrush background = h.level == HealthRowLevel::Error     ? QBrush(errorColor())
                              : h.level == HealthRowLevel::Warning ? QBrush(warningColor())
                                                                   : QBrush();
    for (int c = 0; c < ColumnCount; ++c) table_->item(r, c)->setBackground(background);
    const QString why = h.level == HealthRowLevel::Error ? tr("more than 5 % of samples dropped")
                        : h.level == HealthRowLevel::Warning
                            ? tr("more than 1 % of samples dropped")
                            : QString();
    for (int c = 0; c < ColumnCount; ++c) table_->item(r, c)->setToolTip(why);
  }
}

int HealthPanel::rowCount() const {
  return table_->rowCount();
}

QString HealthPanel::cellText(int row, Column column) const {
  const QTableWidgetItem* item = table_->item(row, column);
  return item != nullptr ? item->text() : QString();
}

QColor HealthPanel::rowBackground(int row) const {
  const QTableWidgetItem* item = table_->item(row, Stream);
  if (item == nullptr || item->background().style() == Qt::NoBrush) return {};
  return item->background().color();
}

QRect HealthPanel::rowRect(int row) const {
  const QTableWidgetItem* first = table_->item(row, Stream);
  const QTableWidgetItem* last = table_->item(row, ColumnCount - 1);
  if (first == nullptr || last == nullptr) return {};
  const QRect r = table_->visualItemRect(first).united(table_->visualItemRect(last));
  return QRect(table_->viewport()->mapTo(this, r.topLeft()), r.size());
}

bool HealthPanel::bannerVisible() const {
  return !banner_->isHidden();
}
QString HealthPanel::bannerText() const {
  return banner_->text();
}
bool HealthPanel::teleopVisible() const {
  return !teleop_->isHidden();
}
QString HealthPanel::teleopText() const {
  return teleop_->text();
}

QString HealthPanel::statusText() const {
  return status_->text();
}

}  // namespace seedumi
