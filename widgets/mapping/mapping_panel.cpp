#include "widgets/mapping/mapping_panel.hpp"

#include <cmath>

#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QTimeZone>
#include <QVBoxLayout>

#include <nlohmann/json.hpp>

#include "core/calibration/calibration_report_io.hpp"
#include "core/errors.hpp"
#include "core/review/discrepancy.hpp"
#include "core/review/review_catalog.hpp"
#include "core/review/review_episode.hpp"
#include "widgets/mapping/calibration_plots.hpp"
#include "widgets/mapping/calibration_report_view.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

namespace seedumi {
namespace {

constexpr TimeNs kDiscrepancyBinNs = 100 * kNsPerMs;
constexpr std::array<const char*, 3> kMappings{"p_minus", "p_plus", "polynomial"};

QString created_text(TimeNs ns) {
  if (ns <= 0) return QStringLiteral("\u2013");
  return QDateTime::fromMSecsSinceEpoch(ns / kNsPerMs, Qt::UTC)
      .toString(QStringLiteral("yyyy-MM-dd HH:mm"));
}

nlohmann::json parse(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  return j.is_discarded() || !j.is_object() ? nlohmann::json::object() : j;
}

// NaN when the metrics do not hold it (a model registered by another tool).
double metric_value(const nlohmann::json& j, const char* mapping, const char* key) {
  const auto m = j.find("mappings");
  if (m == j.end() || !m->is_object() || !m->contains(mapping)) return std::nan("");
  const auto& e = (*m)[mapping];
  return e.contains(key) && e[key].is_number() ? e[key].get<double>() : std::nan("");
}

QString format_rad(double v) {
  return std::isfinite(v) ? QString::number(v, 'f', 4) : QStringLiteral("\u2013");
}

QString join_json_list(const nlohmann::json& j, const char* key) {
  QStringList out;
  if (j.contains(key) && j[key].is_array())
    for (const auto& v : j[key])
      out << QString::fromStdString(v.is_string() ? v.get<std::string>() : v.dump());
  return out.isEmpty() ? QStringLiteral("\u2013") : out.join(QStringLiteral(", "));
}

QTableWidget* make_table(int columns, const QStringList& headers, QWidget* parent) {
  auto* t = new QTableWidget(0, columns, parent);
  t->setHorizontalHeaderLabels(headers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  t->verticalHeader()->hide();
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  return t;
}

}  // namespace

MappingPanel::MappingPanel(MappingRegistry& registry, std::string rig,
                           CalibrationBackend* calibration, ReviewCatalog* catalog, QWidget* parent)
    : QWidget(parent),
      registry_(registry),
      rig_(std::move(rig)),
      calibration_(calibration),
      catalog_(catalog) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  active_ = new QLabel(this);
  active_->setObjectName("active_mapping");
  active_->setWordWrap(true);
  active_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(active_, 1);
  auto* calibrate = new QPushButton(tr("Calibrate\u2026"), this);
  calibrate->setObjectName("calibrate");
  calibrate->setEnabled(calibration_ != nullptr);
  top->addWidget(calibrate, 0, Qt::AlignTop);
  layout->addLayout(top);

  metrics_ =
      make_table(4, {tr("Held-out RMSE (rad)"), tr("free space"), tr("contact"), tr("all")}, this);
  metrics_->setObjectName("mapping_metrics");
  metrics_->setMaximumHeight(112);
  layout->addWidget(metrics_);
  provenance_ = new QLabel(this);
  provenance_->setObjectName("provenance");
  provenance_->setWordWrap(true);
  provenance_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(provenance_);

  auto* history_box = new QGroupBox(tr("Fitted models"), this);
  auto* history_layout = new QVBoxLayout(history_box);
  history_ = make_table(
      5, {tr("Model"), tr("Status"), tr("Created (UTC)"), tr("P+ free"), tr("P+ contact")},
      history_box);
  history_->setObjectName("mapping_history");
  history_->setSelectionBehavior(QAbstractItemView::SelectRows);
  history_->setSelectionMode(QAbstractItemView::SingleSelection);
  history_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  history_layout->addWidget(history_);
  auto* buttons = new QHBoxLayout;
  make_active_ = new QPushButton(tr("Make active"), history_box);
  make_active_->setObjectName("make_active");
  make_active_->setToolTip(
      tr("Switch the rig back to the selected model; the current one is retired"));
  buttons->addWidget(make_active_);
  report_ = new QPushButton(tr("Report\u2026"), history_box);
  report_->setObjectName("show_report");
  report_->setToolTip(tr("The selected model's calibration report, as the wizard showed it"));
  buttons->addWidget(report_);
  message_ = new QLabel(history_box);
  message_->setObjectName("mapping_message");
  message_->setWordWrap(true);
  buttons->addWidget(message_, 1);
  history_layout->addLayout(buttons);
  layout->addWidget(history_box, 1);

  auto* disc_box = new QGroupBox(tr("Human episode vs its replays"), this);
  auto* disc_layout = new QVBoxLayout(disc_box);
  episodes_ = new QComboBox(disc_box);
  episodes_->setObjectName("human_episode");
  disc_layout->addWidget(episodes_);
  plot_ = new ReplayDiscrepancyPlot(disc_box);
  plot_->setMinimumHeight(150);
  disc_layout->addWidget(plot_, 1);
  layout->addWidget(disc_box, 1);
  disc_box->setVisible(catalog_ != nullptr);

  connect(calibrate, &QPushButton::clicked, this, [this] { openWizard(); });
  connect(make_active_, &QPushButton::clicked, this, &MappingPanel::makeSelectedActive);
  connect(report_, &QPushButton::clicked, this, [this] { openReport(); });
  connect(history_, &QTableWidget::itemSelectionChanged, this, &MappingPanel::selectionChanged);
  connect(episodes_, &QComboBox::activated, this, [this](int index) {
    if (index >= 0) showDiscrepancy(episodes_->itemData(index).toString());
  });
  refresh();
}

void MappingPanel::refresh() {
  const QString selected =
      history_->currentRow() >= 0 && history_->currentRow() < int(models_.size())
          ? QString::fromStdString(models_[std::size_t(history_->currentRow())].uid)
          : QString();
  models_ = registry_.models(rig_);
  const auto active = registry_.active(rig_);
  {
    const QSignalBlocker block(history_);
    history_->setRowCount(0);
    for (const MappingEntry& m : models_) {
      const int row = history_->rowCount();
      history_->insertRow(row);
      const nlohmann::json j = parse(m.metrics_json);
      const QStringList cells{
          QString::fromStdString(m.uid), QString::fromUtf8(mapping_state_name(m.state).data()),
          created_text(m.created_ns), format_rad(metric_value(j, "p_plus", "free_rmse_rad")),
          format_rad(metric_value(j, "p_plus", "contact_rmse_rad"))};
      for (int c = 0; c < cells.size(); ++c) {
        auto* item = new QTableWidgetItem(cells[c]);
        if (m.state == MappingState::Active) {
          QFont f = item->font();
          f.setBold(true);
          item->setFont(f);
        }
        history_->setItem(row, c, item);
      }
    }
  }
  if (active) {
    active_->setText(
        tr("<b>Active mapping of rig %1:</b> %2<br>created %3 UTC, active since %4 UTC<br>%5")
            .arg(QString::fromStdString(rig_), QString::fromStdString(active->uid),
                 created_text(active->created_ns), created_text(active->activated_ns.value_or(0)),
                 QString::fromStdString(active->folder.string()).toHtmlEscaped()));
  } else {
    active_->setText(tr("<b>Rig %1 has no active mapping.</b> Calibrate\u2026 fits one.")
                         .arg(QString::fromStdString(rig_)));
  }
  if (!selected.isEmpty() && selectModel(selected)) {
  } else if (active) {
    selectModel(QString::fromStdString(active->uid));
  } else if (!models_.empty()) {
    history_->selectRow(0);
  } else {
    metrics_->setRowCount(0);
    provenance_->setText(QString());
  }
  selectionChanged();

  if (catalog_ != nullptr) {
    const QString current = episodes_->currentData().toString();
    episodes_->clear();
    try {
      for (const ReviewListing& l : catalog_->reviewable_episodes())
        if (l.kind == EpisodeKind::HumanDemo)
          episodes_->addItem(QString::fromStdString(l.label), QString::fromStdString(l.uid));
    } catch (const Error& e) {
      plot_->clearLines(tr("Cannot list episodes: %1").arg(QString::fromStdString(e.what())));
    }
    if (episodes_->count() == 0) plot_->clearLines(tr("No human demonstration in the catalog yet"));
    const int again = episodes_->findData(current);
    if (again >= 0) episodes_->setCurrentIndex(again);
  }
}

bool MappingPanel::selectModel(const QString& uid) {
  for (std::size_t i = 0; i < models_.size(); ++i) {
    if (QString::fromStdString(models_[i].uid) == uid) {
      history_->selectRow(int(i));
      return true;
    }
  }
  return false;
}

void MappingPanel::selectionChanged() {
  const int row = history_->currentRow();
  if (row < 0 || row >= int(models_.size())) {
    make_active_->setEnabled(false);
    report_->setEnabled(false);
    return;
  }
  const MappingEntry& m = models_[std::size_t(row)];
  make_active_->setEnabled(m.state == MappingState::Candidate || m.state == MappingState::Retired);
  report_->setEnabled(true);
  showDetails(m);
}

void MappingPanel::showDetails(const MappingEntry& entry) {
  const nlohmann::json j = parse(entry.metrics_json);
  metrics_->setRowCount(0);
  for (const char* name : kMappings) {
    const int row = metrics_->rowCount();
    metrics_->insertRow(row);
    auto* label = new QTableWidgetItem(mapping_label(QString::fromLatin1(name)));
    label->setForeground(mapping_colour(QString::fromLatin1(name)).darker(120));
    metrics_->setItem(row, 0, label);
    metrics_->setItem(row, 1,
                      new QTableWidgetItem(format_rad(metric_value(j, name, "free_rmse_rad"))));
    metrics_->setItem(row, 2,
                      new QTableWidgetItem(format_rad(metric_value(j, name, "contact_rmse_rad"))));
    metrics_->setItem(row, 3,
                      new QTableWidgetItem(format_rad(metric_value(j, name, "all_rmse_rad"))));
  }
  const nlohmann::json o = j.value("options", nlohmann::json::object());
  auto opt = [&](const char* key) {
    return o.contains(key) ? QString::fromStdString(o[key].dump()) : QStringLiteral("\u2013");
  };
  provenance_->setText(
      tr("<b>%1</b> (%2) \u00B7 scale %3 \u00B7 babbling %4 s, K = %5, f %6 / g %7 hidden, "
         "%8 fine-tuning epoch(s), %9 round(s)<br>training seeds: %10 \u00B7 held-out seeds: %11 "
         "\u00B7 unseen objects: %12")
          .arg(QString::fromStdString(entry.uid),
               QString::fromUtf8(mapping_state_name(entry.state).data()),
               QString::fromStdString(j.value("scale", std::string("\u2013"))), opt("babbling_s"),
               opt("history_length_k"), opt("f_hidden"), opt("g_hidden"), opt("finetune_epochs"))
          .arg(j.contains("rounds") && j["rounds"].is_array() ? QString::number(j["rounds"].size())
                                                              : QStringLiteral("\u2013"))
          .arg(join_json_list(j, "train_seeds"), join_json_list(j, "heldout_seeds"),
               join_json_list(j, "unseen_objects")));
}

QDialog* MappingPanel::openReport() {
  const int row = history_->currentRow();
  if (row < 0 || row >= int(models_.size())) return nullptr;
  const MappingEntry& m = models_[std::size_t(row)];
  CalibrationReport report;
  try {
    report = report_from_json(nlohmann::json::parse(m.metrics_json), m.uid + " (catalog metrics)");
  } catch (const std::exception& e) {
    showMessage(tr("Cannot show the report of %1: %2")
                    .arg(QString::fromStdString(m.uid), QString::fromStdString(e.what())),
                true);
    return nullptr;
  }
  if (report_dialog_ == nullptr) {
    report_dialog_ = new QDialog(this);
    report_dialog_->resize(1100, 720);
    auto* layout = new QVBoxLayout(report_dialog_);
    report_view_ = new CalibrationReportView(report_dialog_);
    layout->addWidget(report_view_);
  }
  const nlohmann::json j = parse(m.metrics_json);
  report_dialog_->setWindowTitle(
      tr("Calibration report: %1 (%2, scale %3)")
          .arg(QString::fromStdString(m.uid), QString::fromUtf8(mapping_state_name(m.state).data()),
               QString::fromStdString(j.value("scale", std::string("\u2013")))));
  report_view_->showReport(report);
  report_dialog_->show();
  report_dialog_->raise();
  return report_dialog_;
}

bool MappingPanel::makeSelectedActive() {
  const int row = history_->currentRow();
  if (row < 0 || row >= int(models_.size())) return false;
  const MappingEntry m = models_[std::size_t(row)];
  try {
    registry_.activate(rig_, m.uid, m.folder, m.metrics_json);
  } catch (const Error& e) {
    showMessage(tr("Cannot make %1 active: %2")
                    .arg(QString::fromStdString(m.uid), QString::fromStdString(e.what())),
                true);
    return false;
  }
  refresh();
  showMessage(tr("%1 is now the active mapping of rig %2")
                  .arg(QString::fromStdString(m.uid), QString::fromStdString(rig_)),
              false);
  emit activeMappingChanged(QString::fromStdString(m.uid));
  return true;
}

bool MappingPanel::showDiscrepancy(const QString& human_uid) {
  if (catalog_ == nullptr) return false;
  const std::string uid = human_uid.toStdString();
  try {
    const ReviewEpisode human = ReviewEpisode::open(catalog_->episode_folder(uid));
    const JointTrack* h = human.track(ReviewTrack::HumanEncoders);
    if (h == nullptr) {
      plot_->clearLines(tr("%1 has no human encoder stream").arg(human_uid));
      return false;
    }
    std::vector<DiscrepancyLine> lines;
    for (const std::string& replay_uid : catalog_->replays_of(uid)) {
      const ReviewEpisode replay = ReviewEpisode::open(catalog_->episode_folder(replay_uid));
      const JointTrack* robot = replay.track(ReviewTrack::RobotEncoders);
      if (robot == nullptr) continue;
      const DiscrepancySeries s =
          discrepancy_series(*h, *robot, human.duration_ns(), kDiscrepancyBinNs);
      DiscrepancyLine line;
      line.name = tr("replay %1").arg(QString::fromStdString(replay_uid));
      line.bin_s = double(s.bin_ns) * 1e-9;
      line.overall_rms_rad = s.overall_rms_rad;
      for (const DiscrepancyBin& b : s.bins)
        line.rms_rad.push_back(b.pairs > 0 ? b.rms_rad : std::nan(""));
      lines.push_back(std::move(line));
    }
    if (lines.empty()) {
      plot_->clearLines(tr("%1 has no replay with a robot encoder stream yet").arg(human_uid));
      return false;
    }
    plot_->setLines(std::move(lines), tr("%1 vs its replays").arg(human_uid));
    return true;
  } catch (const Error& e) {
    plot_->clearLines(tr("Cannot compare %1: %2").arg(human_uid, QString::fromStdString(e.what())));
    return false;
  }
}

CalibrationWizard* MappingPanel::openWizard() {
  if (calibration_ == nullptr) return nullptr;
  if (wizard_ == nullptr) {
    wizard_ = new CalibrationWizard(*calibration_, this);
    wizard_->setWindowFlag(Qt::Window);
    wizard_->setAttribute(Qt::WA_DeleteOnClose);
    connect(wizard_, &CalibrationWizard::mappingAccepted, this, [this](const QString& uid) {
      refresh();
      selectModel(uid);
      showMessage(tr("%1 accepted and made active").arg(uid), false);
      emit activeMappingChanged(uid);
    });
  }
  wizard_->show();
  wizard_->raise();
  return wizard_;
}

CalibrationWizard* MappingPanel::wizard() const {
  return wizard_.data();
}

void MappingPanel::showMessage(const QString& text, bool problem) {
  message_->setText(text);
  message_->setStyleSheet(problem ? QStringLiteral("color: #b00000") : QString());
}

}  // namespace seedumi
