#include "widgets/eval/eval_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/errors.hpp"
#include "widgets/eval/campaign_dialog.hpp"
#include "widgets/eval/eval_matrix.hpp"

namespace seedumi {
namespace {

QString label_text(const std::optional<bool>& success) {
  if (!success) return QObject::tr("unlabelled");
  return *success ? QObject::tr("success") : QObject::tr("failure");
}

}  // namespace

EvalPanel::EvalPanel(EvalBackend& backend, QWidget* parent) : QWidget(parent), backend_(backend) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Campaign:"), this));
  campaigns_ = new QComboBox(this);
  campaigns_->setObjectName("eval_campaign");
  campaigns_->setMinimumContentsLength(16);
  top->addWidget(campaigns_, 1);
  define_ = new QPushButton(tr("New\u2026"), this);
  open_file_ = new QPushButton(tr("From file\u2026"), this);
  run_ = new QPushButton(tr("\u25B6 Run"), this);
  run_->setObjectName("eval_run");
  pause_ = new QPushButton(tr("Pause"), this);
  pause_->setObjectName("eval_pause");
  report_ = new QPushButton(tr("Report\u2026"), this);
  for (QPushButton* b : {define_, open_file_, run_, pause_, report_}) top->addWidget(b);
  layout->addLayout(top);
  buildOperatorRow();
  layout->addWidget(operator_);
  layout->addWidget(operator_row_);
  status_ = new QLabel(tr("No campaign yet: New\u2026 defines one."), this);
  status_->setObjectName("eval_status");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  matrix_ = new QTableWidget(this);
  matrix_->setObjectName("eval_matrix");
  matrix_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(matrix_, 3);
  lift_ = new QLabel(this);
  lift_->setWordWrap(true);
  layout->addWidget(lift_);
  rollouts_ = new QTableWidget(0, 5, this);
  rollouts_->setObjectName("eval_rollouts");
  rollouts_->setHorizontalHeaderLabels(
      {tr("cell"), tr("rollout episode"), tr("ended"), tr("counts"), tr("label")});
  rollouts_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  rollouts_->verticalHeader()->setVisible(false);
  rollouts_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(rollouts_, 2);
  message_ = new QLabel(this);
  message_->setObjectName("eval_message");
  message_->setWordWrap(true);
  layout->addWidget(message_);

  connect(campaigns_, &QComboBox::currentIndexChanged, this, [this] { showState(); });
  connect(define_, &QPushButton::clicked, this, [this] { openDefinition(); });
  connect(open_file_, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Campaign definition"), {}, tr("JSON (*.json)"));
    if (!file.isEmpty()) defineFromFile(file);
  });
  connect(run_, &QPushButton::clicked, this, [this] { run(); });
  connect(pause_, &QPushButton::clicked, this, [this] { pause(); });
  connect(report_, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Report folder"));
    if (!dir.isEmpty()) writeReport(dir);
  });
  refresh();
}

void EvalPanel::buildOperatorRow() {
  operator_ =
      new QCheckBox(tr("Operator-paced on the live rig (reset, start, label each rollout)"), this);
  operator_->setObjectName("eval_operator");
  const std::string why = backend_.operator_unavailable();
  operator_->setEnabled(why.empty());
  operator_->setToolTip(why.empty() ? tr("Rollouts run on the studio's rig, one at a time")
                                    : QString::fromStdString(why));
  operator_row_ = new QWidget(this);
  auto* row = new QHBoxLayout(operator_row_);
  row->setContentsMargins(0, 0, 0, 0);
  prompt_ = new QLabel(operator_row_);
  prompt_->setObjectName("eval_prompt");
  prompt_->setWordWrap(true);
  prompt_->setStyleSheet("font-weight: bold;");
  row->addWidget(prompt_, 1);
  start_rollout_ = new QPushButton(tr("\u25B6 Start rollout"), operator_row_);
  start_rollout_->setObjectName("eval_start_rollout");
  stop_rollout_ = new QPushButton(tr("\u25A0 Stop"), operator_row_);
  stop_rollout_->setObjectName("eval_stop_rollout");
  success_ = new QPushButton(tr("\u2714 Success"), operator_row_);
  success_->setObjectName("eval_success");
  failure_ = new QPushButton(tr("\u2718 Failure"), operator_row_);
  failure_->setObjectName("eval_failure");
  for (QPushButton* b : {start_rollout_, stop_rollout_, success_, failure_}) row->addWidget(b);
  connect(start_rollout_, &QPushButton::clicked, this, [this] { answer(OperatorAnswer::Start); });
  connect(stop_rollout_, &QPushButton::clicked, this, [this] { answer(OperatorAnswer::Stop); });
  connect(success_, &QPushButton::clicked, this, [this] { answer(OperatorAnswer::Success); });
  connect(failure_, &QPushButton::clicked, this, [this] { answer(OperatorAnswer::Failure); });
  operator_row_->setVisible(false);
}

void EvalPanel::showPrompt(const OperatorPrompt& p) {
  using Step = OperatorPrompt::Step;
  step_ = p.step;
  const QString cell = QString::fromStdString(p.cell);
  switch (p.step) {
    case Step::AwaitStart:
      prompt_->setText(tr("Reset the scene for %1, rollout %2 of %3, then press Start rollout.")
                           .arg(cell)
                           .arg(p.rollout)
                           .arg(p.of));
      break;
    case Step::Running:
      prompt_->setText(tr("%1, rollout %2 of %3 running: Stop ends it (it counts); Pause ends "
                          "it without counting.")
                           .arg(cell)
                           .arg(p.rollout)
                           .arg(p.of));
      break;
    case Step::AwaitLabel:
      prompt_->setText(
          tr("%1: rollout %2 ended %3. Success or failure?")
              .arg(cell, QString::fromStdString(p.episode_uid), QString::fromStdString(p.end)));
      break;
    case Step::None:
      prompt_->clear();
      break;
  }
  operator_row_->setVisible(p.step != Step::None);
  start_rollout_->setVisible(p.step == Step::AwaitStart);
  stop_rollout_->setVisible(p.step == Step::Running);
  success_->setVisible(p.step == Step::AwaitLabel);
  failure_->setVisible(p.step == Step::AwaitLabel);
}

void EvalPanel::answer(OperatorAnswer a) {
  if (step_ == OperatorPrompt::Step::None) return;
  backend_.answer(a);
}

void EvalPanel::refresh() {
  const std::string keep = selectedCampaign();
  {
    const QSignalBlocker block(campaigns_);
    campaigns_->clear();
    for (const std::string& name : backend_.campaigns())
      campaigns_->addItem(QString::fromStdString(name), QString::fromStdString(name));
    const int i = campaigns_->findData(QString::fromStdString(keep));
    if (i >= 0) campaigns_->setCurrentIndex(i);
  }
  showState();
}

bool EvalPanel::selectCampaign(const std::string& name) {
  const int i = campaigns_->findData(QString::fromStdString(name));
  if (i < 0) return false;
  campaigns_->setCurrentIndex(i);
  showState();
  return true;
}

std::string EvalPanel::selectedCampaign() const {
  return campaigns_->currentData().toString().toStdString();
}

void EvalPanel::showState() {
  const std::string name = selectedCampaign();
  updateButtons();
  if (name.empty()) {
    matrix_->clear();
    matrix_->setRowCount(0);
    matrix_->setColumnCount(0);
    rollouts_->setRowCount(0);
    lift_->clear();
    return;
  }
  CampaignState state;
  try {
    state = backend_.state(name);
  } catch (const Error& e) {
    message_->setText(QString::fromStdString(e.what()));
    return;
  }
  const EvalReport report = build_report(state);
  fill_eval_matrix(*matrix_, report);
  lift_->setText(eval_lift_text(report));
  int labelled = 0, unlabelled = 0;
  for (const CellResult& c : report.cells) {
    labelled += c.labelled();
    unlabelled += c.unlabelled;
  }
  QString status = tr("%1 of %2 rollouts done (%3 labelled, %4 waiting for a label) \u00B7 "
                      "%5 tasks \u00D7 %6 backbones \u00D7 %7 conditions \u00D7 %8 rollouts")
                       .arg(report.done)
                       .arg(report.planned)
                       .arg(labelled)
                       .arg(unlabelled)
                       .arg(report.tasks.size())
                       .arg(report.backbones.size())
                       .arg(report.conditions.size())
                       .arg(state.campaign.rollouts_per_cell);
  if (running_ == name)
    status = tr("Running \u2014 ") + status;
  else if (report.done < report.planned && report.done > 0)
    status = tr("Paused \u2014 ") + status + tr(" \u00B7 Run resumes with what is missing");
  status_->setText(status);
  rollouts_->setRowCount(int(report.rollouts.size()));
  for (int r = 0; r < int(report.rollouts.size()); ++r) {
    const RolloutDetail& d = report.rollouts[static_cast<std::size_t>(report.rollouts.size()) - 1 -
                                             static_cast<std::size_t>(r)];  // newest first
    const auto cell = QStringLiteral("%1 / %2 / %3")
                          .arg(QString::fromStdString(d.task), QString::fromStdString(d.backbone),
                               QString::fromUtf8(export_condition_name(d.condition).data(),
                                                 int(export_condition_name(d.condition).size())));
    const QStringList values = {
        cell, QString::fromStdString(d.outcome.episode_uid), QString::fromStdString(d.outcome.end),
        d.outcome.counts ? tr("yes") : tr("no (redone)"), label_text(d.outcome.success)};
    for (int c = 0; c < values.size(); ++c)
      rollouts_->setItem(r, c, new QTableWidgetItem(values[c]));
  }
}

void EvalPanel::updateButtons() {
  const bool busy = backend_.busy();
  const bool have = !selectedCampaign().empty();
  run_->setEnabled(have && !busy);
  pause_->setEnabled(busy);
  report_->setEnabled(have);
  define_->setEnabled(!busy);
  open_file_->setEnabled(!busy);
  campaigns_->setEnabled(!busy);
  operator_->setEnabled(!busy && backend_.operator_unavailable().empty());
}

bool EvalPanel::run() {
  message_->clear();
  const std::string name = selectedCampaign();
  if (name.empty()) {
    message_->setText(tr("Define a campaign first (New\u2026)."));
    return false;
  }
  bool started = false;
  try {
    started = startRun(name);
  } catch (const Error& e) {  // e.g. the campaign left the catalog
    message_->setText(QString::fromStdString(e.what()));
    return false;
  }
  if (!started) {
    message_->setText(tr("A campaign is running already."));
    return false;
  }
  running_ = name;
  showState();
  return true;
}

bool EvalPanel::startRun(const std::string& name) {
  auto changed = [this] { showState(); };
  auto finished = [this](const std::string& message) {
    running_.clear();
    showPrompt({});
    message_->setText(message.empty() ? tr("Campaign complete: every cell has its rollouts.")
                                      : QString::fromStdString(message));
    showState();
  };
  if (!operator_->isChecked()) return backend_.start(name, changed, finished);
  return backend_.start_operator(name, changed, finished,
                                 [this](const OperatorPrompt& p) { showPrompt(p); });
}

void EvalPanel::pause() {
  if (!backend_.busy()) return;
  if (step_ != OperatorPrompt::Step::None)
    backend_.answer(OperatorAnswer::Pause);
  else
    backend_.pause();
  message_->setText(tr("Pausing: the rollout in progress ends safely, then the run stops."));
}

bool EvalPanel::writeReport(const QString& dir) {
  try {
    const auto png = backend_.write_report(selectedCampaign(), dir.toStdString());
    message_->setText(tr("Report written: %1 (and report.md, report.csv)")
                          .arg(QString::fromStdString(png.string())));
    return true;
  } catch (const Error& e) {
    message_->setText(QString::fromStdString(e.what()));
    return false;
  }
}

CampaignDialog* EvalPanel::openDefinition() {
  auto* dialog = new CampaignDialog(backend_, this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &QDialog::accepted, this, [this, dialog] {
    refresh();
    selectCampaign(dialog->definedName());
  });
  dialog->show();
  return dialog;
}

bool EvalPanel::defineFromFile(const QString& file) {
  message_->clear();
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) {
    message_->setText(tr("Cannot read %1: %2").arg(file, f.errorString()));
    return false;
  }
  try {
    const std::string name =
        backend_.define(f.readAll().toStdString(), QFileInfo(file).absolutePath().toStdString());
    refresh();
    selectCampaign(name);
    return true;
  } catch (const Error& e) {
    message_->setText(QString::fromStdString(e.what()));
    return false;
  }
}

}  // namespace seedumi
