#include "widgets/session_panel.hpp"

#include <chrono>
#include <exception>

#include <QComboBox>
#include <QFormLayout>
#include <QFrame>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QShortcut>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>

namespace seedumi {
namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// 83.4 s -> "01:23.4"
QString minutes_seconds(double seconds, int decimals) {
  const int minutes = static_cast<int>(seconds / 60.0);
  const double rest = seconds - 60.0 * minutes;
  return QStringLiteral("%1:%2")
      .arg(minutes, 2, 10, QLatin1Char('0'))
      .arg(rest, decimals > 0 ? 3 + decimals : 2, 'f', decimals, QLatin1Char('0'));
}

void fill_combo(QComboBox* combo, const std::vector<SessionChoice>& choices) {
  const QString keep = combo->currentData().toString();
  combo->clear();
  for (const auto& c : choices) {
    // The identifier is shown too: it is what the CLI, the catalog and the exports use.
    const QString text = c.title.isEmpty()  ? c.name
                         : c.name.isEmpty() ? c.title
                                            : QStringLiteral("%1  (%2)").arg(c.title, c.name);
    combo->addItem(text, c.name);
  }
  const int index = combo->findData(keep);
  if (index >= 0) combo->setCurrentIndex(index);
}

}  // namespace

SessionPanel::SessionPanel(SessionBackend& backend, QWidget* parent)
    : QWidget(parent), backend_(backend), clock_(&steady_now_ns) {
  buildUi();
  reloadChoices();
  countdown_timer_ = new QTimer(this);
  countdown_timer_->setInterval(1000);
  connect(countdown_timer_, &QTimer::timeout, this, &SessionPanel::countdownTick);
  elapsed_timer_ = new QTimer(this);
  // Runs from the first start on: session time and throughput tick between episodes too.
  elapsed_timer_->setInterval(100);
  connect(elapsed_timer_, &QTimer::timeout, this, &SessionPanel::refreshDisplay);

  // Application-wide, so a foot pedal works whichever studio window has focus;
  // text fields still get their own Space and letters (they claim them first).
  const auto shortcut = [this](QKeySequence keys, auto slot) {
    auto* s = new QShortcut(keys, this);
    s->setContext(Qt::ApplicationShortcut);
    connect(s, &QShortcut::activated, this, slot);
  };
  shortcut(QKeySequence(Qt::Key_Space), &SessionPanel::toggleStartStop);
  shortcut(QKeySequence(Qt::Key_Delete), &SessionPanel::discardLast);
  shortcut(QKeySequence(Qt::Key_S), [this] { labelLast(true); });
  shortcut(QKeySequence(Qt::Key_F), [this] { labelLast(false); });
  refreshDisplay();
}

void SessionPanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);

  auto* form = new QFormLayout;
  task_ = new QComboBox(this);
  object_ = new QComboBox(this);
  operator_ = new QLineEdit(this);
  operator_->setPlaceholderText(tr("operator name"));
  countdown_ = new QSpinBox(this);
  countdown_->setRange(0, 10);
  countdown_->setValue(3);
  countdown_->setSuffix(tr(" s"));
  countdown_->setSpecialValueText(tr("off"));
  countdown_->setToolTip(tr("3-2-1 countdown before recording starts; 0 starts at once."));
  // One Task row on a sim rig: the sim task (its catalog task follows it, hidden); with no sim
  // task the catalog task is picked below it as what the episodes record as. Off the sim only
  // the catalog task.
  form_ = form;
  buildSetupUi(form);
  task_label_ = new QLabel(tr("Task"), this);
  form->addRow(task_label_, task_);
  form->addRow(tr("Object"), object_);
  form->addRow(tr("Operator"), operator_);
  form->addRow(tr("Countdown"), countdown_);
  buildMethodUi(form);
  layout->addLayout(form);

  status_ = new QLabel(this);
  status_->setAlignment(Qt::AlignCenter);
  status_->setMinimumHeight(44);
  QFont big = status_->font();
  big.setPointSizeF(big.pointSizeF() * 1.6);
  big.setBold(true);
  status_->setFont(big);
  layout->addWidget(status_);

  auto* buttons = new QGridLayout;
  const auto button = [this](const QString& text, const QString& tip) {
    auto* b = new QPushButton(text, this);
    b->setToolTip(tip);
    b->setFocusPolicy(Qt::NoFocus);  // keys go to the shortcuts, never to a focused button
    return b;
  };
  start_ = button(tr("\u25B6 Start  [Space]"), tr("Start an episode (after the countdown)."));
  stop_ = button(tr("\u25A0 Stop  [Space]"), tr("Stop the episode in progress."));
  discard_ = button(tr("Discard last  [Del]"), tr("Move the last episode to the bin."));
  rerecord_ = button(tr("Re-record"), tr("Discard the last episode and record it again."));
  success_ = button(tr("\u2714 Success  [S]"), tr("Label the last episode a success."));
  failure_ = button(tr("\u2718 Failure  [F]"), tr("Label the last episode a failure."));
  // Object names let tests and scripts find the buttons without reaching into the panel.
  start_->setObjectName(QStringLiteral("startButton"));
  stop_->setObjectName(QStringLiteral("stopButton"));
  discard_->setObjectName(QStringLiteral("discardButton"));
  rerecord_->setObjectName(QStringLiteral("reRecordButton"));
  success_->setObjectName(QStringLiteral("successButton"));
  failure_->setObjectName(QStringLiteral("failureButton"));
  task_->setObjectName(QStringLiteral("taskCombo"));
  object_->setObjectName(QStringLiteral("objectCombo"));
  operator_->setObjectName(QStringLiteral("operatorEdit"));
  start_->setMinimumHeight(36);
  stop_->setMinimumHeight(36);
  buttons->addWidget(start_, 0, 0);
  buttons->addWidget(stop_, 0, 1);
  buttons->addWidget(discard_, 1, 0);
  buttons->addWidget(rerecord_, 1, 1);
  layout->addLayout(buttons);
  connect(start_, &QPushButton::clicked, this, &SessionPanel::requestStart);
  connect(stop_, &QPushButton::clicked, this, &SessionPanel::requestStop);
  connect(discard_, &QPushButton::clicked, this, &SessionPanel::discardLast);
  connect(rerecord_, &QPushButton::clicked, this, &SessionPanel::reRecord);
  connect(success_, &QPushButton::clicked, this, [this] { labelLast(true); });
  connect(failure_, &QPushButton::clicked, this, [this] { labelLast(false); });

  auto* line = new QFrame(this);
  line->setFrameShape(QFrame::HLine);
  line->setFrameShadow(QFrame::Sunken);
  layout->addWidget(line);
  last_ = new QLabel(this);
  last_->setWordWrap(true);
  last_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(last_);
  auto* labels = new QGridLayout;
  labels->addWidget(success_, 0, 0);
  labels->addWidget(failure_, 0, 1);
  layout->addLayout(labels);

  counters_ = new QLabel(this);
  throughput_ = new QLabel(this);
  throughput_->setToolTip(
      tr("Successful demonstrations per 30 minutes of session time (paper, F3),\n"
         "extrapolated from the time since the first start of this session."));
  QFont bold = throughput_->font();
  bold.setBold(true);
  throughput_->setFont(bold);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(counters_);
  layout->addWidget(throughput_);
  buildTeleopUi(layout);
  layout->addWidget(message_);
  layout->addStretch(1);
}

void SessionPanel::setClock(Clock clock) {
  clock_ = clock ? std::move(clock) : Clock(&steady_now_ns);
  refreshDisplay();
}

void SessionPanel::setCountdownSeconds(int seconds) {
  countdown_->setValue(seconds);
}
int SessionPanel::countdownSeconds() const {
  return countdown_->value();
}
void SessionPanel::setOperatorName(const QString& name) {
  operator_->setText(name);
}

void SessionPanel::reloadChoices() {
  attempt(tr("Reading tasks and objects"), [this] {
    fill_combo(task_, backend_.tasks());
    fill_combo(object_, backend_.objects());
    reloadSetupChoices();
  });
}

void SessionPanel::toggleStartStop() {
  if (state_ == State::Idle) {
    requestStart();
  } else {
    requestStop();
  }
}

void SessionPanel::requestStart() {
  if (state_ != State::Idle) return;
  countdown_left_ = countdown_->value();
  if (countdown_left_ <= 0) {
    startNow();
    return;
  }
  setState(State::CountingDown);
  countdown_timer_->start();
}

void SessionPanel::countdownTick() {
  if (state_ != State::CountingDown) return;
  if (--countdown_left_ > 0) {
    refreshDisplay();
    return;
  }
  countdown_timer_->stop();
  startNow();
}

void SessionPanel::startNow() {
  const SessionEpisodeRequest request{task_->currentData().toString(),
                                      object_->currentData().toString(),
                                      operator_->text().trimmed()};
  QString uid;
  if (!attempt(tr("Starting the episode"), [&] { uid = backend_.start_episode(request); })) {
    setState(State::Idle);
    return;
  }
  episode_started_ns_ = now_ns();
  if (!session_started_ns_) {
    session_started_ns_ = episode_started_ns_;
    method_charged_ns_ = episode_started_ns_;
  }
  showMessage(tr("Recording %1.").arg(uid), false);
  setState(State::Recording);
  elapsed_timer_->start();
  emit episodeStarted(uid);
}

void SessionPanel::requestStop() {
  if (state_ == State::CountingDown) {
    countdown_timer_->stop();
    showMessage(tr("Countdown cancelled."), false);
    setState(State::Idle);
    return;
  }
  if (state_ != State::Recording) return;
  SessionEpisodeResult result;
  const bool ok = attempt(tr("Stopping the episode"), [&] { result = backend_.stop_episode(); });
  setState(State::Idle);
  if (!ok) return;
  std::optional<bool> detected;
  if (result.verdict) detected = result.verdict->outcome == VerdictOutcome::Success;
  episodes_.push_back(
      {result.uid, result.duration_s, result.status, detected, false, result.method});
  last_result_ = result;
  if (result.verdict) {
    verdict_->setText(tr("Verdict of %1: %2 %3 \u2014 %4")
                          .arg(result.uid, *detected ? tr("\u2714 SUCCESS") : tr("\u2718 FAILURE"),
                               tr("(%1)").arg(result.verdict->detector), result.verdict->reason));
    verdict_->setStyleSheet(*detected ? QStringLiteral("color: #1b5e20; font-weight: bold;")
                                      : QStringLiteral("color: #b71c1c; font-weight: bold;"));
  } else {
    verdict_->setText(tr("Verdict: no detector (no sim task) \u2014 label it with S or F."));
    verdict_->setStyleSheet(QString());
  }
  if (result.verdict && result.error.isEmpty()) {
    showMessage(tr("Saved %1, labelled by the detector; S/F override.").arg(result.uid), false);
  } else if (result.error.isEmpty()) {
    showMessage(tr("Saved %1. Label it: S success, F failure.").arg(result.uid), false);
  } else {
    showMessage(tr("Saved %1 with a recorder error: %2").arg(result.uid, result.error), true);
  }
  refreshDisplay();
  emit episodeStopped(result);
}

void SessionPanel::labelLast(bool success) {
  Episode* last = lastEpisode();
  if (last == nullptr || last->discarded) return;
  if (!attempt(tr("Labelling"), [&] { backend_.set_success(last->uid, success); })) return;
  last->success = success;
  showMessage(success ? tr("%1 labelled success.").arg(last->uid)
                      : tr("%1 labelled failure.").arg(last->uid),
              false);
  refreshDisplay();
  emit episodeLabelled(last->uid, success);
}

void SessionPanel::discardLast() {
  if (state_ == State::CountingDown) {
    requestStop();
    return;
  }
  if (state_ == State::Recording) requestStop();
  Episode* last = lastEpisode();
  if (last == nullptr || last->discarded) return;
  if (!attempt(tr("Discarding"), [&] { backend_.discard(last->uid); })) return;
  last->discarded = true;
  showMessage(tr("%1 moved to the bin.").arg(last->uid), false);
  refreshDisplay();
  emit episodeDiscarded(last->uid);
}

void SessionPanel::reRecord() {
  if (state_ == State::CountingDown) return;
  const Episode* last = lastEpisode();
  if (state_ == State::Idle && (last == nullptr || last->discarded)) return;
  discardLast();
  if (state_ == State::Idle) requestStart();
}

SessionPanel::Episode* SessionPanel::lastEpisode() {
  return episodes_.empty() ? nullptr : &episodes_.back();
}
const SessionPanel::Episode* SessionPanel::lastEpisode() const {
  return episodes_.empty() ? nullptr : &episodes_.back();
}

int SessionPanel::episodeCount() const {
  int n = 0;
  for (const auto& e : episodes_) n += e.discarded ? 0 : 1;
  return n;
}

int SessionPanel::successCount() const {
  int n = 0;
  for (const auto& e : episodes_) n += !e.discarded && e.success == true ? 1 : 0;
  return n;
}

int SessionPanel::failureCount() const {
  int n = 0;
  for (const auto& e : episodes_) n += !e.discarded && e.success == false ? 1 : 0;
  return n;
}

double SessionPanel::sessionElapsedS() const {
  return session_started_ns_ ? double(now_ns() - *session_started_ns_) * 1e-9 : 0.0;
}

double SessionPanel::throughputPer30Min() const {
  const double elapsed_s = sessionElapsedS();
  return elapsed_s > 0.0 ? double(successCount()) * kThroughputWindowS / elapsed_s : 0.0;
}

std::optional<QString> SessionPanel::lastEpisodeUid() const {
  const Episode* last = lastEpisode();
  return last != nullptr ? std::optional<QString>(last->uid) : std::nullopt;
}

std::optional<bool> SessionPanel::lastEpisodeSuccess() const {
  const Episode* last = lastEpisode();
  return last != nullptr ? last->success : std::nullopt;
}

QString SessionPanel::statusText() const {
  return status_->text();
}
QString SessionPanel::messageText() const {
  return message_->text();
}
QString SessionPanel::throughputText() const {
  return throughput_->text();
}

void SessionPanel::setState(State state) {
  if (state_ == state) return;
  state_ = state;
  refreshDisplay();
  emit stateChanged(state_);
}

void SessionPanel::showMessage(const QString& text, bool is_error) {
  message_->setText(text);
  message_->setStyleSheet(is_error ? QStringLiteral("color: #b71c1c; font-weight: bold;")
                                   : QString());
}

void SessionPanel::refreshDisplay() {
  switch (state_) {
    case State::Idle:
      status_->setText(tr("Ready"));
      status_->setStyleSheet(QStringLiteral("color: #2e7d32;"));
      break;
    case State::CountingDown:
      status_->setText(tr("Starting in %1\u2026").arg(countdown_left_));
      status_->setStyleSheet(QStringLiteral("color: #e65100;"));
      break;
    case State::Recording:
      status_->setText(tr("\u25CF REC  %1")
                           .arg(minutes_seconds(double(now_ns() - episode_started_ns_) * 1e-9, 1)));
      status_->setStyleSheet(
          QStringLiteral("color: white; background: #c62828; border-radius: 4px;"));
      break;
  }
  const bool idle = state_ == State::Idle;
  const Episode* last = lastEpisode();
  const bool has_last = last != nullptr && !last->discarded;
  start_->setEnabled(idle);
  stop_->setEnabled(!idle);
  discard_->setEnabled(!idle || has_last);
  rerecord_->setEnabled(state_ == State::Recording || (idle && has_last));
  success_->setEnabled(has_last);
  failure_->setEnabled(has_last);
  task_->setEnabled(idle);
  object_->setEnabled(idle);
  operator_->setEnabled(idle);

  if (last == nullptr) {
    last_->setText(tr("Last episode: none yet"));
  } else {
    const QString label = last->discarded  ? tr("in the bin")
                          : !last->success ? tr("not labelled")
                          : *last->success ? tr("\u2714 success")
                                           : tr("\u2718 failure");
    last_->setText(tr("Last episode: %1\n%2 s, %3 \u2014 %4")
                       .arg(last->uid)
                       .arg(last->duration_s, 0, 'f', 1)
                       .arg(last->status, label));
  }
  counters_->setText(tr("Episodes: %1    Successes: %2    Failures: %3    Session: %4")
                         .arg(episodeCount())
                         .arg(successCount())
                         .arg(failureCount())
                         .arg(minutes_seconds(sessionElapsedS(), 0)));
  throughput_->setText(
      session_started_ns_
          ? tr("Throughput: %1 successful / 30 min").arg(throughputPer30Min(), 0, 'f', 1)
          : tr("Throughput: \u2014 (starts with the first episode)"));
  if (method_throughput_ != nullptr) refreshTeleop();
}

}  // namespace seedumi
