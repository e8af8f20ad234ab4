#include "widgets/mapping/calibration_runner.hpp"

#include <cmath>
#include <exception>

#include <QMetaObject>

namespace seedumi {

CalibrationRunner::CalibrationRunner(CalibrationOptions options, QObject* parent)
    : QObject(parent), session_(std::make_unique<CalibrationSession>(std::move(options))) {}

CalibrationRunner::~CalibrationRunner() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

bool CalibrationRunner::reset(CalibrationOptions options) {
  if (busy_) return false;
  session_ = std::make_unique<CalibrationSession>(std::move(options));
  return true;
}

bool CalibrationRunner::start(std::vector<CalibrationStep> steps) {
  if (busy_) return false;
  if (worker_.joinable()) worker_.join();  // the last run's thread has ended (finished was sent)
  busy_ = true;
  cancel_ = false;
  last_post_ = {};
  worker_ = std::thread([this, steps = std::move(steps)]() mutable { work(std::move(steps)); });
  return true;
}

void CalibrationRunner::cancel() {
  cancel_ = true;
}

void CalibrationRunner::post(const CalibrationProgress& p) {
  const bool important = p.has_sample || std::isfinite(p.train_loss) || std::isfinite(p.val_loss) ||
                         p.done == p.total || p.done <= 1;
  const auto now = std::chrono::steady_clock::now();
  if (!important && now - last_post_ < std::chrono::milliseconds(kMinIntervalMs)) return;
  last_post_ = now;
  QMetaObject::invokeMethod(
      this, [this, p] { emit progressed(p); }, Qt::QueuedConnection);
}

void CalibrationRunner::work(std::vector<CalibrationStep> steps) {
  StepOutcome outcome = StepOutcome::Done;
  QString error;
  const CalibrationProgressFn progress = [this](const CalibrationProgress& p) { post(p); };
  try {
    for (const CalibrationStep step : steps) {
      StageResult r = StageResult::Done;
      switch (step) {
        case CalibrationStep::Babble:
          r = session_->babble(progress, &cancel_);
          break;
        case CalibrationStep::FitInitial:
          r = session_->fit_initial(progress, &cancel_);
          break;
        case CalibrationStep::Demonstrate:
          r = session_->demonstrate(progress, &cancel_);
          break;
        case CalibrationStep::RefineRound:
          r = session_->refine_round(progress, &cancel_);
          break;
        case CalibrationStep::Evaluate:
          r = session_->evaluate(progress, &cancel_);
          break;
      }
      if (r == StageResult::Cancelled) {
        outcome = StepOutcome::Cancelled;
        break;
      }
    }
  } catch (const std::exception& e) {
    outcome = StepOutcome::Failed;
    error = QString::fromStdString(e.what());
  }
  QMetaObject::invokeMethod(
      this,
      [this, outcome, error] {
        if (worker_.joinable()) worker_.join();  // returns at once: work() has returned
        busy_ = false;
        emit finished(outcome, error);
      },
      Qt::QueuedConnection);
}

}  // namespace seedumi
