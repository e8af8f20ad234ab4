#include "widgets/mapping/calibration_pages.hpp"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "widgets/mapping/calibration_plots.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

namespace seedumi {
namespace {

QString qs(std::string_view s) {
  return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size()));
}

QString stage_words(CalibrationStage stage) {
  switch (stage) {
    case CalibrationStage::Babbling:
      return QObject::tr("Motor babbling");
    case CalibrationStage::Recording:
      return QObject::tr("Recording");
    case CalibrationStage::FitMapping:
      return QObject::tr("Fitting f\u03B80");
    case CalibrationStage::Demonstrations:
      return QObject::tr("Human demonstrations");
    case CalibrationStage::PairedReplay:
      return QObject::tr("Paired replay");
    case CalibrationStage::FitForwardModel:
      return QObject::tr("Fitting the forward model g\u03C6");
    case CalibrationStage::FineTune:
      return QObject::tr("Fine-tuning (Eq. 1)");
    case CalibrationStage::Evaluate:
      return QObject::tr("Evaluating on held-out grasps");
  }
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Robot check

RobotCheckPage::RobotCheckPage(CalibrationWizard& wizard) : wizard_(wizard) {
  setTitle(tr("Robot check"));
  setSubTitle(
      tr("The rig's robot hand is opened and the command guard must arm from its measured "
         "position before anything moves it."));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  scale_ = new QComboBox(this);
  scale_->setObjectName("scale");
  scale_->addItem(tr("Tiny (smoke test, ~30 s)"), int(CalibrationScale::Tiny));
  scale_->addItem(tr("Quick (minutes)"), int(CalibrationScale::Quick));
  scale_->addItem(tr("Paper (250 paired episodes, hours)"), int(CalibrationScale::Paper));
  scale_->setCurrentIndex(scale_->findData(int(wizard_.scale())));
  form->addRow(tr("Scale:"), scale_);
  unseen_ = new QComboBox(this);
  unseen_->setObjectName("unseen_object");
  unseen_->addItem(tr("none (every object is trained on)"), QString());
  for (const std::string& o : wizard_.backend().calibration_objects())
    unseen_->addItem(qs(o), qs(o));
  unseen_->setToolTip(
      tr("An object left out of paired training and only evaluated: how the new "
         "mapping does on an object it has never seen"));
  form->addRow(tr("Unseen object:"), unseen_);
  layout->addLayout(form);
  estimate_ = new QLabel(this);
  estimate_->setWordWrap(true);
  layout->addWidget(estimate_);
  auto* again = new QPushButton(tr("Check again"), this);
  again->setObjectName("check_robot");
  auto* row = new QHBoxLayout;
  row->addWidget(again);
  row->addStretch(1);
  layout->addLayout(row);
  report_ = new QLabel(this);
  report_->setObjectName("robot_check_report");
  report_->setWordWrap(true);
  report_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(report_, 1);
  connect(again, &QPushButton::clicked, this, &RobotCheckPage::runCheck);
  auto update_options = [this] {
    wizard_.setScale(CalibrationScale(scale_->currentData().toInt()));
    const QString unseen = unseen_->currentData().toString();
    wizard_.setUnseenObject(unseen.isEmpty() ? std::nullopt
                                             : std::optional<std::string>(unseen.toStdString()));
    const CalibrationOptions o = wizard_.options();
    estimate_->setText(
        tr("Babbling %1 s of robot time; %2 training, %3 validation and %6 test grasps per "
           "object; f and g: %4 epochs, fine-tuning %5 epochs.")
            .arg(o.babbling_s, 0, 'f', 0)
            .arg(o.train_grasps_per_object)
            .arg(o.heldout_grasps_per_object)
            .arg(o.f_epochs)
            .arg(o.finetune_epochs)
            .arg(o.test_grasps_per_object));
  };
  connect(scale_, &QComboBox::currentIndexChanged, this, update_options);
  connect(unseen_, &QComboBox::currentIndexChanged, this, update_options);
  update_options();
}

void RobotCheckPage::initializePage() {
  if (!checked_) runCheck();
}

void RobotCheckPage::runCheck() {
  report_->setText(tr("Opening the robot\u2026"));
  // The backend outlives the wizard: a check still running when the wizard closes must not call
  // into a deleted page.
  QPointer<RobotCheckPage> self(this);
  checking_ = wizard_.backend().check_robot([self](const RobotCheckResult& r) {
    if (self) self->showCheck(r);
  });
  if (!checking_) report_->setText(tr("A stage is still running; check again when it stops."));
}

void RobotCheckPage::showCheck(const RobotCheckResult& result) {
  checking_ = false;
  result_ = result;
  checked_ = true;
  const QString tick = result_.ok ? QStringLiteral("\u2713") : QStringLiteral("\u2717");
  QString text =
      tr("<b>%1 %2</b><br>Rig: %3 (MuJoCo scene %4)<br>")
          .arg(tick, result_.ok ? tr("The robot is ready") : tr("The robot is not ready"),
               QString::fromStdString(wizard_.rig()),
               QString::fromStdString(result_.scene).toHtmlEscaped());
  if (!result_.arm_result.empty()) {
    text += tr("Command guard: %1; %2 of %3 ticks sent, largest step %4 rad (bound %5 rad); "
               "index_mcp_flex followed a 0.2 rad request by %6 rad.<br>Guard: %7")
                .arg(QString::fromStdString(result_.arm_result))
                .arg(result_.ticks_sent)
                .arg(result_.ticks)
                .arg(result_.max_step_rad, 0, 'f', 4)
                .arg(result_.step_bound_rad, 0, 'f', 4)
                .arg(result_.moved_rad, 0, 'f', 3)
                .arg(QString::fromStdString(result_.guard_status).toHtmlEscaped());
  }
  if (!result_.ok)
    text += tr("<br><font color='#b00000'>%1</font>")
                .arg(QString::fromStdString(result_.problem).toHtmlEscaped());
  report_->setText(text);
  emit completeChanged();
}

bool RobotCheckPage::isComplete() const {
  return checked_ && result_.ok;
}

bool RobotCheckPage::validatePage() {
  wizard_.prepareSession();
  return true;
}

// ---------------------------------------------------------------------------------------------
// StagePage

StagePage::StagePage(CalibrationWizard& wizard, int id, QString title, QString subtitle)
    : wizard_(wizard), id_(id) {
  setTitle(title);
  setSubTitle(subtitle);
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  status_ = new QLabel(this);
  status_->setObjectName("stage_status");
  row->addWidget(status_, 1);
  run_button_ = new QPushButton(tr("Run again"), this);
  run_button_->setObjectName("run_stage");
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  cancel_button_->setObjectName("cancel_stage");
  row->addWidget(run_button_);
  row->addWidget(cancel_button_);
  layout->addLayout(row);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("stage_progress");
  layout->addWidget(progress_);
  body_ = new QVBoxLayout;
  layout->addLayout(body_, 1);
  run_button_->setEnabled(false);
  cancel_button_->setEnabled(false);
  connect(run_button_, &QPushButton::clicked, this, &StagePage::run);
  connect(cancel_button_, &QPushButton::clicked, this, &StagePage::cancel);
  connect(&wizard_, &CalibrationWizard::stepsFinished, this, &StagePage::finished);
  connect(&wizard_, &CalibrationWizard::progressed, this, [this](const CalibrationProgress& p) {
    if (!owns_run_) return;
    status_->setText(
        stage_words(p.stage) + (p.round > 0 ? tr(", round %1").arg(p.round) : QString()) +
        (p.detail.empty() ? QString() : QStringLiteral(": ") + QString::fromStdString(p.detail)));
    if (p.total > 0) setProgress(p.done, p.total);
    onProgress(p);
  });
}

void StagePage::initializePage() {
  if (state_ != State::Done) run();
}

void StagePage::cleanupPage() {
  if (state_ == State::Running) cancel();
  pending_ = false;
}

bool StagePage::isComplete() const {
  return state_ == State::Done;
}

QString StagePage::statusText() const {
  return status_->text();
}

void StagePage::setStatus(const QString& text) {
  status_->setText(text);
}

void StagePage::setProgress(std::size_t done, std::size_t total) {
  // QProgressBar is int; babbling at paper scale is 600k samples, well inside.
  progress_->setRange(0, int(total));
  progress_->setValue(int(std::min(done, total)));
}

void StagePage::markDone() {
  state_ = State::Done;
  run_button_->setEnabled(true);
  emit completeChanged();
}

void StagePage::run() {
  if (state_ == State::Running || state_ == State::Cancelling) return;
  if (wizard_.backend().busy()) {
    pending_ = true;  // another page's cancelled run is still winding down
    setStatus(tr("Waiting for the cancelled stage to stop\u2026"));
    return;
  }
  startNow();
}

void StagePage::startNow() {
  pending_ = false;
  wizard_.invalidateAfter(id_);
  if (!wizard_.startSteps(steps())) return;
  owns_run_ = true;
  state_ = State::Running;
  progress_->setRange(0, 0);  // busy until the first count arrives
  run_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  setStatus(tr("Starting\u2026"));
  onStarted();
  emit completeChanged();
}

void StagePage::cancel() {
  if (state_ != State::Running) return;
  state_ = State::Cancelling;
  cancel_button_->setEnabled(false);
  setStatus(tr("Cancelling\u2026"));
  wizard_.backend().cancel();
}

void StagePage::markStale() {
  if (state_ == State::Running || state_ == State::Cancelling) return;
  state_ = State::Idle;
  progress_->reset();
  run_button_->setEnabled(false);
  emit completeChanged();
}

void StagePage::finished(StepOutcome outcome, const QString& error) {
  if (!owns_run_) {
    // Another page's run ended: start ours if it was asked for meanwhile.
    if (pending_ && wizard_.currentPage() == this) startNow();
    return;
  }
  owns_run_ = false;
  cancel_button_->setEnabled(false);
  run_button_->setEnabled(true);
  switch (outcome) {
    case StepOutcome::Done:
      state_ = State::Done;
      if (progress_->maximum() == 0) progress_->setRange(0, 1);
      progress_->setValue(progress_->maximum());
      onDone();
      break;
    case StepOutcome::Cancelled:
      state_ = State::Cancelled;
      progress_->setRange(0, 1);
      progress_->setValue(0);
      setStatus(tr("Cancelled; earlier stages are kept. Run again to repeat this one."));
      break;
    case StepOutcome::Failed:
      state_ = State::Failed;
      progress_->setRange(0, 1);
      progress_->setValue(0);
      setStatus(tr("Failed: %1").arg(error));
      break;
  }
  emit completeChanged();
}

// ---------------------------------------------------------------------------------------------
// Babbling

BabblingPage::BabblingPage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::Babbling, tr("Motor babbling"),
                tr("The robot sweeps every joint through its range under the command guard while "
                   "its exoskeleton unit records the encoders (paper M.1).")) {
  const HandLayout& hand = HandLayout::wuji();
  traces_ =
      new CommandTracePlot({*hand.index_of("thumb_cmc_flex"), *hand.index_of("index_mcp_flex"),
                            *hand.index_of("middle_pip"), *hand.index_of("little_mcp_abd")},
                           this);
  body()->addWidget(traces_, 1);
}

void BabblingPage::onStarted() {
  traces_->clear();
}

void BabblingPage::onProgress(const CalibrationProgress& p) {
  if (p.sample)
    traces_->append(double(p.done) * 1e-3, p.sample->command_rad, p.sample->encoder_rad);
  setStatus(tr("Motor babbling: %1 of %2 samples (%3 s of robot time)")
                .arg(p.done)
                .arg(p.total)
                .arg(double(p.done) * 1e-3, 0, 'f', 0));
}

void BabblingPage::onDone() {
  setStatus(tr("Babbling done: %1 samples").arg(wizard_.backend().report().babbling_samples));
}

// ---------------------------------------------------------------------------------------------
// Fit

FitPage::FitPage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::Fit, tr("Fit the first mapping"),
                tr("f\u03B80 (an MLP on the encoders and their history) and the per-joint "
                   "polynomial baseline, fitted on the babbling.")) {
  loss_ = new LossCurvePlot(tr("f\u03B80 loss per epoch (normalised)"), this);
  body()->addWidget(loss_, 1);
}

void FitPage::onStarted() {
  train_.clear();
  val_.clear();
  loss_->setSeries({});
}

void FitPage::onProgress(const CalibrationProgress& p) {
  if (p.stage != CalibrationStage::FitMapping || p.done == 0) return;
  train_.resize(std::max(train_.size(), p.done), std::nan(""));
  val_.resize(std::max(val_.size(), p.done), std::nan(""));
  train_[p.done - 1] = p.train_loss.value_or(std::nan(""));
  val_[p.done - 1] = p.val_loss.value_or(std::nan(""));
  loss_->setSeries({{tr("train"), QColor(120, 120, 120), train_, Qt::DashLine},
                    {tr("validation"), mapping_colour("p_minus").darker(130), val_}});
  setStatus(tr("Fitting f\u03B80: epoch %1 of %2, validation loss %3")
                .arg(p.done)
                .arg(p.total)
                .arg(p.val_loss.value_or(std::nan("")), 0, 'g', 4));
}

void FitPage::onDone() {
  const CalibrationReport& r = wizard_.backend().report();
  if (val_.empty()) {
    loss_->setSeries({{tr("validation"), mapping_colour("p_minus").darker(130), r.f0_loss}});
  }
  setStatus(tr("f\u03B80 fitted: best validation loss %1; polynomial baseline fitted")
                .arg(r.f0_val_loss, 0, 'g', 4));
}

// ---------------------------------------------------------------------------------------------
// Demonstrations and paired replay

namespace {
enum ObjectColumn : int { kObjectName = 0, kObjectRole, kDemos, kReplays };
}

ReplayPage::ReplayPage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::Replay, tr("Demonstrations and paired replay"),
                tr("Human grasps of every calibration object, then the training grasps replayed "
                   "on the robot through f\u03B80; the first forward model g\u03C6 and the first "
                   "fine-tuning round follow (paper M.2).")) {
  table_ = new QTableWidget(0, 4, this);
  table_->setObjectName("object_progress");
  table_->setHorizontalHeaderLabels(
      {tr("Object"), tr("Role"), tr("Demonstrations"), tr("Replays")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  body()->addWidget(table_, 1);
}

void ReplayPage::onStarted() {
  const CalibrationOptions& o = wizard_.backend().options();
  table_->setRowCount(0);
  objects_.clear();
  for (const std::string& object : wizard_.backend().calibration_objects()) {
    const bool unseen = std::find(o.unseen_objects.begin(), o.unseen_objects.end(), object) !=
                        o.unseen_objects.end();
    ObjectRow r;
    r.row = table_->rowCount();
    table_->insertRow(r.row);
    table_->setItem(r.row, kObjectName, new QTableWidgetItem(qs(object)));
    table_->setItem(r.row, kObjectRole,
                    new QTableWidgetItem(unseen ? tr("unseen: evaluated only") : tr("trained on")));
    r.demos.total = int((unseen ? 0 : o.train_grasps_per_object) + o.heldout_grasps_per_object +
                        o.test_grasps_per_object);
    r.replays.total = unseen ? 0 : int(o.train_grasps_per_object);
    table_->setItem(r.row, kDemos, new QTableWidgetItem);
    table_->setItem(r.row, kReplays, new QTableWidgetItem);
    show(r.row, kDemos, r.demos);
    show(r.row, kReplays, r.replays);
    objects_.emplace(object, r);
  }
}

void ReplayPage::show(int row, int column, const Count& count) {
  QTableWidgetItem* item = table_->item(row, column);
  if (count.total == 0) {
    item->setText(tr("\u2013"));  // an unseen object is never replayed for training
    return;
  }
  item->setText(tr("%1 / %2").arg(count.done).arg(count.total));
  if (count.done >= count.total) item->setForeground(QColor(0x2c, 0xa0, 0x2c));
}

void ReplayPage::bump(const std::string& object, int column) {
  const auto it = objects_.find(object);
  if (it == objects_.end()) return;
  Count& count = column == kDemos ? it->second.demos : it->second.replays;
  ++count.done;
  show(it->second.row, column, count);
}

void ReplayPage::onProgress(const CalibrationProgress& p) {
  if (p.stage == CalibrationStage::Demonstrations) bump(p.detail, kDemos);
  if (p.stage == CalibrationStage::PairedReplay) bump(p.detail, kReplays);
}

void ReplayPage::onDone() {
  const CalibrationReport& r = wizard_.backend().report();
  setStatus(
      tr("%1 training and %2 held-out grasps; round 1 replayed and fine-tuned (%3 paired rows)")
          .arg(r.train_seeds.size())
          .arg(r.heldout_seeds.size())
          .arg(r.paired_rows));
}

// ---------------------------------------------------------------------------------------------
// Fine-tuning rounds

FineTunePage::FineTunePage(CalibrationWizard& wizard)
    : StagePage(wizard, CalibrationWizard::FineTune, tr("Fine-tuning"),
                tr("Each round refits the forward model g\u03C6 on every replay so far and "
                   "fine-tunes the mapping with Eq. 1. One more round replays the demonstrations "
                   "through the fine-tuned mapping first.")) {
  auto* plots = new QHBoxLayout;
  forward_ = new LossCurvePlot(tr("g\u03C6 validation loss per epoch"), this);
  finetune_ = new LossCurvePlot(tr("Eq. 1 loss per epoch"), this);
  plots->addWidget(forward_);
  plots->addWidget(finetune_);
  body()->addLayout(plots, 2);
  rounds_ = new QTableWidget(0, 4, this);
  rounds_->setObjectName("rounds");
  rounds_->setHorizontalHeaderLabels({tr("Round"), tr("g\u03C6 best val. loss"),
                                      tr("Eq. 1 final loss"), tr("P+ held-out RMSE (rad)")});
  rounds_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  rounds_->verticalHeader()->hide();
  rounds_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  body()->addWidget(rounds_, 1);
  more_ = new QPushButton(tr("One more round"), this);
  more_->setObjectName("one_more_round");
  auto* row = new QHBoxLayout;
  row->addStretch(1);
  row->addWidget(more_);
  body()->addLayout(row);
  runButton()->hide();  // "One more round" is this page's run
  connect(more_, &QPushButton::clicked, this, &FineTunePage::oneMoreRound);
}

void FineTunePage::initializePage() {
  // The first round ran on the replay page; this page shows it and runs further ones on request.
  if (state() != State::Done && wizard_.stagePage(CalibrationWizard::Replay)->isComplete() &&
      !wizard_.backend().busy() && wizard_.backend().rounds_done() > 0) {
    showRounds();
    setStatus(tr("%1 round(s) done").arg(wizard_.backend().rounds_done()));
    setProgress(1, 1);
    markDone();
    return;
  }
  StagePage::initializePage();
}

void FineTunePage::oneMoreRound() {
  run();
}

void FineTunePage::onStarted() {
  more_->setEnabled(false);
  live_g_.clear();
  live_ft_.clear();
}

void FineTunePage::onProgress(const CalibrationProgress& p) {
  if (p.done == 0) return;
  std::vector<double>* live = p.stage == CalibrationStage::FitForwardModel ? &live_g_
                              : p.stage == CalibrationStage::FineTune      ? &live_ft_
                                                                           : nullptr;
  if (live == nullptr) return;
  // g: validation loss per epoch; Eq. 1: its total (what the report keeps per epoch).
  const double v =
      (p.stage == CalibrationStage::FineTune ? p.train_loss : p.val_loss).value_or(std::nan(""));
  live->resize(std::max(live->size(), p.done), std::nan(""));
  (*live)[p.done - 1] = v;
  showRounds();
}

void FineTunePage::onDone() {
  live_g_.clear();
  live_ft_.clear();
  more_->setEnabled(true);
  showRounds();
  setStatus(tr("%1 round(s) done").arg(wizard_.backend().rounds_done()));
}

void FineTunePage::showRounds() {
  // Read the report only while the worker is idle; during a run only the live curve changes.
  std::vector<PlotSeries> g, ft;
  auto round_colour = [](std::size_t i) {
    return mapping_colour("p_plus").darker(100 + int(i) * 30);
  };
  std::size_t done = 0;
  if (!wizard_.backend().busy()) {
    const CalibrationReport& r = wizard_.backend().report();
    done = r.rounds.size();
    rounds_->setRowCount(0);
    for (std::size_t i = 0; i < r.rounds.size(); ++i) {
      const RoundReport& rr = r.rounds[i];
      g.push_back({tr("round %1").arg(rr.round), round_colour(i), rr.g_loss});
      ft.push_back({tr("round %1").arg(rr.round), round_colour(i), rr.finetune_loss});
      const int row = rounds_->rowCount();
      rounds_->insertRow(row);
      rounds_->setItem(row, 0, new QTableWidgetItem(QString::number(rr.round)));
      rounds_->setItem(row, 1, new QTableWidgetItem(QString::number(rr.g_val_loss, 'g', 4)));
      rounds_->setItem(
          row, 2,
          new QTableWidgetItem(rr.finetune_loss.empty()
                                   ? QStringLiteral("\u2013")
                                   : QString::number(rr.finetune_loss.back(), 'g', 4)));
      rounds_->setItem(
          row, 3,
          new QTableWidgetItem(
              rr.p_plus ? QString::number(rr.p_plus->overall.all.overall_rmse_rad, 'f', 4)
                        : tr("scored with the next round or the report")));
    }
    cached_g_ = g;
    cached_ft_ = ft;
  } else {
    g = cached_g_;
    ft = cached_ft_;
    done = g.size();
  }
  if (!live_g_.empty())
    g.push_back(
        {tr("round %1 (running)").arg(done + 1), round_colour(done), live_g_, Qt::DashLine});
  if (!live_ft_.empty())
    ft.push_back(
        {tr("round %1 (running)").arg(done + 1), round_colour(done), live_ft_, Qt::DashLine});
  forward_->setSeries(std::move(g));
  finetune_->setSeries(std::move(ft));
}

}  // namespace seedumi
