// The session panel's sim-task and teleoperation part: the setup combos, the
// task's start and verdict, the per-method throughput and the e-stop.
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QTimer>
#include <QVBoxLayout>

#include "widgets/session_panel.hpp"

namespace seedumi {
namespace {

std::size_t method_index(CollectionMethod m) {
  return static_cast<std::size_t>(m);
}

QString method_title(CollectionMethod m) {
  return m == CollectionMethod::Teleoperation ? QObject::tr("teleoperation")
                                              : QObject::tr("human demo");
}

// The mapping combo's data: "<kind>:<uid>", so the debug choice cannot be mistaken for a
// learned mapping of the same uid.
QString mapping_key(MappingChoiceKind kind, const QString& uid) {
  return (kind == MappingChoiceKind::SimIdealDebug ? QStringLiteral("debug:")
                                                   : QStringLiteral("learned:")) +
         uid;
}

}  // namespace

void SessionPanel::buildSetupUi(QFormLayout* form) {
  sim_task_ = new QComboBox(this);
  sim_task_->setObjectName(QStringLiteral("simTaskCombo"));
  sim_task_->setToolTip(
      tr("The sim task the rig runs (resources/sim/tasks/) and the catalog task its episodes "
         "are recorded as; none: the rig's calibration schedule, recorded as the task picked "
         "below."));
  form->addRow(tr("Task"), sim_task_);
  connect(sim_task_, &QComboBox::activated, this, [this] { applySetupFromCombos(); });
}

void SessionPanel::buildMethodUi(QFormLayout* form) {
  method_ = new QComboBox(this);
  method_->setObjectName(QStringLiteral("methodCombo"));
  method_->addItem(tr("Human demo"), int(CollectionMethod::HumanDemo));
  method_->addItem(tr("Teleoperation"), int(CollectionMethod::Teleoperation));
  method_->setToolTip(
      tr("Human demo: the operator's exoskeleton is recorded.\n"
         "Teleoperation: the robot follows the operator through the mapping, "
         "and the robot side is recorded."));
  mapping_ = new QComboBox(this);
  mapping_->setObjectName(QStringLiteral("mappingCombo"));
  mapping_->setToolTip(
      tr("Only mappings that passed validation are offered; the sim's ideal "
         "mapping is a debugging aid, not condition T."));
  mapping_label_ = new QLabel(tr("Mapping"), this);
  form->addRow(tr("Method"), method_);
  form->addRow(mapping_label_, mapping_);
  const auto changed = [this] { applySetupFromCombos(); };
  connect(method_, &QComboBox::activated, this, changed);
  connect(mapping_, &QComboBox::activated, this, changed);
}

void SessionPanel::buildTeleopUi(QVBoxLayout* layout) {
  task_start_ = new QLabel(this);
  task_start_->setObjectName(QStringLiteral("taskStartLabel"));
  task_start_->setWordWrap(true);
  task_start_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(task_start_);

  teleop_box_ = new QWidget(this);
  auto* row = new QHBoxLayout(teleop_box_);
  row->setContentsMargins(0, 0, 0, 0);
  estop_ = new QPushButton(tr("E-STOP  [F12]"), teleop_box_);
  estop_->setObjectName(QStringLiteral("estopButton"));
  estop_->setFocusPolicy(Qt::NoFocus);
  estop_->setMinimumHeight(48);
  estop_->setToolTip(
      tr("Disables the robot hand at once and ends teleoperation.\n"
         "F12 works from every studio window. Apply the setup again to restart."));
  estop_->setStyleSheet(QStringLiteral(
      "QPushButton { background: #c62828; color: white; font-weight: bold; font-size: 16pt; "
      "border: 2px solid #7f0000; border-radius: 6px; } QPushButton:pressed { background: "
      "#7f0000; }"));
  resume_ = new QPushButton(tr("Resume"), teleop_box_);
  resume_->setObjectName(QStringLiteral("resumeButton"));
  resume_->setFocusPolicy(Qt::NoFocus);
  resume_->setMinimumHeight(48);
  resume_->setToolTip(
      tr("After the operator's stream was lost the robot holds; it never "
         "resumes by itself. Enabled only then."));
  row->addWidget(estop_, 2);
  row->addWidget(resume_, 1);
  layout->addWidget(teleop_box_);
  teleop_state_label_ = new QLabel(this);
  teleop_state_label_->setObjectName(QStringLiteral("teleopStateLabel"));
  teleop_state_label_->setWordWrap(true);
  layout->addWidget(teleop_state_label_);
  connect(estop_, &QPushButton::clicked, this, &SessionPanel::emergencyStop);
  connect(resume_, &QPushButton::clicked, this, &SessionPanel::resumeTeleop);
  // Application-wide and never claimed by a text field: the e-stop works whatever has focus.
  auto* key = new QShortcut(QKeySequence(Qt::Key_F12), this);
  key->setContext(Qt::ApplicationShortcut);
  connect(key, &QShortcut::activated, this, &SessionPanel::emergencyStop);

  verdict_ = new QLabel(this);
  verdict_->setObjectName(QStringLiteral("verdictLabel"));
  verdict_->setWordWrap(true);
  verdict_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  verdict_->setText(tr("Verdict: none yet"));
  layout->addWidget(verdict_);
  method_throughput_ = new QLabel(this);
  method_throughput_->setObjectName(QStringLiteral("methodThroughputLabel"));
  method_throughput_->setToolTip(
      tr("Successful demonstrations per 30 minutes of the wall time each method was selected "
         "in this session (paper, efficiency figure)."));
  layout->addWidget(method_throughput_);

  poll_timer_ = new QTimer(this);
  poll_timer_->setInterval(100);
  connect(poll_timer_, &QTimer::timeout, this, &SessionPanel::pollBackend);
  poll_timer_->start();
}

void SessionPanel::reloadSetupChoices() {
  sim_task_->clear();
  sim_task_->addItem(tr("none (calibration schedule)"), QString());
  sim_task_choices_ = backend_.sim_tasks();
  for (const auto& c : sim_task_choices_)
    sim_task_->addItem(c.title.isEmpty() ? c.name : QStringLiteral("%1  (%2)").arg(c.title, c.name),
                       c.name);
  mapping_->clear();
  for (const auto& m : backend_.teleop_mappings()) {
    const QString text = m.kind == MappingChoiceKind::SimIdealDebug
                             ? tr("DEBUG: sim ideal mapping (not condition T)")
                             : (m.title.isEmpty() ? m.uid : m.title);
    mapping_->addItem(text, mapping_key(m.kind, m.uid));
  }
  if (mapping_->count() == 0) mapping_->addItem(tr("no validated mapping in the catalog"), {});
  // The rig may already run a task or teleoperation (a task rig file, --task, --method): the
  // pickers show that, not the first entry, or the operator reads a setup the rig does not run.
  applied_ = backend_.current_setup();
  mapping_->setCurrentIndex(0);
  selectSetupInCombos(applied_);
  pollBackend();
  refreshDisplay();
}

void SessionPanel::followSimTask() {
  const bool sim_rig = !sim_task_choices_.empty();
  form_->setRowVisible(sim_task_, sim_rig);
  task_label_->setText(sim_rig ? tr("Records as") : tr("Task"));
  const QString tip = tr("Set by the sim task %1: its episodes are recorded as this.");
  for (const SessionChoice& c : sim_task_choices_) {
    if (c.name != applied_.sim_task) continue;
    const int t = task_->findData(c.catalog_task);
    if (t >= 0) task_->setCurrentIndex(t);
    const int o = object_->findData(c.catalog_object);
    if (!c.catalog_object.isEmpty() && o >= 0) object_->setCurrentIndex(o);
    // The sim task is the one Task control; the catalog task it records as is in its title.
    form_->setRowVisible(task_, false);
    task_->setEnabled(false);
    object_->setEnabled(c.catalog_object.isEmpty() && state_ == State::Idle);
    task_->setToolTip(tip.arg(c.name));
    object_->setToolTip(c.catalog_object.isEmpty() ? QString() : tip.arg(c.name));
    return;
  }
  form_->setRowVisible(task_, true);
  task_->setToolTip(sim_rig ? tr("What the calibration schedule's episodes are recorded as.")
                            : QString());
  object_->setToolTip(QString());
}

void SessionPanel::selectSetupInCombos(const SessionSetup& s) {
  sim_task_->setCurrentIndex(std::max(0, sim_task_->findData(s.sim_task)));
  method_->setCurrentIndex(std::max(0, method_->findData(int(s.method))));
  const int m = mapping_->findData(mapping_key(s.mapping_kind, s.mapping_uid));
  if (m >= 0) mapping_->setCurrentIndex(m);
}

void SessionPanel::chooseSetup(const SessionSetup& setup) {
  selectSetupInCombos(setup);
  applySetupFromCombos();
}

void SessionPanel::applySetupFromCombos() {
  if (applying_ || state_ != State::Idle) return;
  SessionSetup next;
  next.sim_task = sim_task_->currentData().toString();
  next.method = static_cast<CollectionMethod>(method_->currentData().toInt());
  if (next.method == CollectionMethod::Teleoperation) {
    const QString key = mapping_->currentData().toString();
    if (key.isEmpty()) {
      showMessage(tr("Teleoperation needs a validated mapping (P- or P+): fit and validate one "
                     "in the Mapping panel first."),
                  true);
      selectSetupInCombos(applied_);
      refreshDisplay();
      return;
    }
    next.mapping_kind = key.startsWith(QStringLiteral("debug:")) ? MappingChoiceKind::SimIdealDebug
                                                                 : MappingChoiceKind::Learned;
    next.mapping_uid = key.section(QLatin1Char(':'), 1);
  }
  applying_ = true;
  const bool ok = attempt(tr("Setting up the rig"), [&] { backend_.apply_setup(next); });
  applying_ = false;
  if (!ok) {
    selectSetupInCombos(applied_);
  } else {
    chargeMethodTime();  // the time so far belongs to the method selected until now
    applied_ = next;
    showMessage(tr("Rig set up: %1, %2%3.")
                    .arg(next.sim_task.isEmpty() ? tr("no task") : tr("task %1").arg(next.sim_task),
                         method_title(next.method),
                         next.method == CollectionMethod::Teleoperation
                             ? tr(" through %1").arg(mapping_->currentText())
                             : QString()),
                false);
  }
  pollBackend();
  refreshDisplay();
  if (ok) emit setupApplied(applied_);
}

void SessionPanel::chargeMethodTime() {
  const std::int64_t now = now_ns();
  if (session_started_ns_) {
    const std::int64_t from = std::max(method_charged_ns_, *session_started_ns_);
    if (now > from) method_elapsed_s_[method_index(applied_.method)] += double(now - from) * 1e-9;
  }
  method_charged_ns_ = now;
}

double SessionPanel::methodElapsedS(CollectionMethod method) const {
  double s = method_elapsed_s_[method_index(method)];
  if (session_started_ns_ && method == applied_.method) {
    const std::int64_t from = std::max(method_charged_ns_, *session_started_ns_);
    if (now_ns() > from) s += double(now_ns() - from) * 1e-9;
  }
  return s;
}

int SessionPanel::methodSuccessCount(CollectionMethod method) const {
  int n = 0;
  for (const auto& e : episodes_) n += !e.discarded && e.method == method && e.success == true;
  return n;
}

double SessionPanel::methodThroughputPer30Min(CollectionMethod method) const {
  const double s = methodElapsedS(method);
  return s > 0.0 ? double(methodSuccessCount(method)) * kThroughputWindowS / s : 0.0;
}

QString SessionPanel::methodThroughputText() const {
  return method_throughput_->text();
}
QString SessionPanel::taskStartText() const {
  return task_start_->text();
}
QString SessionPanel::verdictText() const {
  return verdict_->text();
}
QString SessionPanel::teleopStateText() const {
  return teleop_state_label_->text();
}
bool SessionPanel::resumeEnabled() const {
  return resume_->isEnabled();
}

void SessionPanel::emergencyStop() {
  // Before anything else, and whatever the panel's state: the hand goes off now.
  if (!attempt(tr("E-stop"), [this] { backend_.estop(); })) return;
  showMessage(tr("E-STOP: the robot hand is disabled. Apply the setup again to restart "
                 "teleoperation."),
              true);
  pollBackend();
}

void SessionPanel::resumeTeleop() {
  if (teleop_state_ != TeleopLinkState::StreamLost) return;
  attempt(tr("Resuming"), [this] { backend_.request_resume(); });
  pollBackend();
}

void SessionPanel::pollBackend() {
  if (state_ == State::Recording && backend_.task_demo_finished()) {
    // The task's script ended: the episode is over, the detector has judged it.
    requestStop();
  }
  const std::optional<SessionTaskStart> start = backend_.task_start();
  if (!start) {
    task_start_->setText(applied_.sim_task.isEmpty() ? tr("Task start: no sim task selected")
                                                     : tr("Task start: \u2014"));
  } else {
    task_start_->setText(tr("Task %1, demo %2, seed %3\n%4")
                             .arg(start->task)
                             .arg(start->demo)
                             .arg(start->seed)
                             .arg(start->start_poses.join(QLatin1Char('\n'))));
  }
  teleop_state_ = backend_.teleop_state();
  refreshTeleop();
}

void SessionPanel::refreshTeleop() {
  const bool teleop = applied_.method == CollectionMethod::Teleoperation;
  teleop_box_->setVisible(teleop);
  teleop_state_label_->setVisible(teleop);
  mapping_->setVisible(applied_.method == CollectionMethod::Teleoperation ||
                       method_->currentData().toInt() == int(CollectionMethod::Teleoperation));
  mapping_label_->setVisible(mapping_->isVisible());
  resume_->setEnabled(teleop_state_ == TeleopLinkState::StreamLost);
  const QString detail = backend_.teleop_state_text();
  QString text;
  QString style;
  switch (teleop_state_) {
    case TeleopLinkState::Off:
      text = tr("Teleoperation: off");
      break;
    case TeleopLinkState::Running:
      text = tr("Teleoperation: running \u2014 the robot follows the operator");
      style = QStringLiteral("color: #2e7d32; font-weight: bold;");
      break;
    case TeleopLinkState::StreamLost:
      text = tr("HUMAN STREAM LOST \u2014 the robot holds; press Resume once the operator is back");
      style = QStringLiteral("color: white; background: #e65100; font-weight: bold; padding: 3px;");
      break;
    case TeleopLinkState::Stopped:
      text = tr("STOPPED \u2014 the robot hand is off");
      style = QStringLiteral("color: white; background: #b71c1c; font-weight: bold; padding: 3px;");
      break;
  }
  // While running the figures are the Health panel's (a second copy here only crowds the
  // E-STOP); when the robot holds or stopped, the loop's reason is what the operator needs.
  const bool show_detail = !detail.isEmpty() && teleop_state_ != TeleopLinkState::Running;
  teleop_state_label_->setText(show_detail ? text + QStringLiteral("\n") + detail : text);
  teleop_state_label_->setToolTip(detail);
  teleop_state_label_->setStyleSheet(style);

  method_throughput_->setText(
      tr("Per 30 min: human demo %1 (%2 ok in %3 min)  \u00B7  teleoperation %4 (%5 ok in %6 min)")
          .arg(methodThroughputPer30Min(CollectionMethod::HumanDemo), 0, 'f', 1)
          .arg(methodSuccessCount(CollectionMethod::HumanDemo))
          .arg(methodElapsedS(CollectionMethod::HumanDemo) / 60.0, 0, 'f', 1)
          .arg(methodThroughputPer30Min(CollectionMethod::Teleoperation), 0, 'f', 1)
          .arg(methodSuccessCount(CollectionMethod::Teleoperation))
          .arg(methodElapsedS(CollectionMethod::Teleoperation) / 60.0, 0, 'f', 1));
  const bool idle = state_ == State::Idle;
  sim_task_->setEnabled(idle);
  method_->setEnabled(idle);
  mapping_->setEnabled(idle);
  followSimTask();
}

}  // namespace seedumi
