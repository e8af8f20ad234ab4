#include "app/studio/studio_calibration_backend.hpp"

#include <exception>

#include <QMetaObject>

#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/pipelines/calibration/sim_robot_check.hpp"
#include "core/errors.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi::studio {

StudioCalibrationBackend::StudioCalibrationBackend(DataRoot root, Catalog& catalog, std::string rig,
                                                   QObject* parent)
    : QObject(parent),
      root_(std::move(root)),
      catalog_(catalog),
      rig_(std::move(rig)),
      worker_catalog_(catalog.path()),
      calibration_(std::make_unique<CatalogCalibration>(
          root_, worker_catalog_, rig_, calibration_options(CalibrationScale::Quick))) {}

StudioCalibrationBackend::~StudioCalibrationBackend() {
  cancel_.cancel();
  if (worker_.joinable()) worker_.join();
}

std::vector<std::string> StudioCalibrationBackend::calibration_objects() const {
  std::vector<std::string> names;
  for (const SimObject o : kCalibrationObjects) names.emplace_back(object_name(o));
  return names;
}

bool StudioCalibrationBackend::reset(CalibrationScale scale, const CalibrationOptions& options) {
  if (busy_) return false;
  calibration_ = std::make_unique<CatalogCalibration>(root_, worker_catalog_, rig_, options);
  scale_ = scale;
  return true;
}

bool StudioCalibrationBackend::run_on_worker(std::function<void()> job,
                                             std::function<void()> done) {
  if (busy_) return false;
  if (worker_.joinable()) worker_.join();  // the last run's thread has ended (done was sent)
  busy_ = true;
  cancel_.reset();
  last_post_ = {};
  worker_ = std::thread([this, job = std::move(job), done = std::move(done)] {
    job();
    QMetaObject::invokeMethod(
        this,
        [this, done] {
          if (worker_.joinable()) worker_.join();  // returns at once: the job has returned
          busy_ = false;
          done();
        },
        Qt::QueuedConnection);
  });
  return true;
}

bool StudioCalibrationBackend::start(std::vector<CalibrationStep> steps, ProgressFn progress,
                                     FinishedFn finished) {
  if (busy_) return false;
  progress_ = std::move(progress);
  auto outcome = std::make_shared<StepOutcome>(StepOutcome::Done);
  auto error = std::make_shared<std::string>();
  return run_on_worker(
      [this, steps = std::move(steps), outcome, error] { work(steps, *outcome, *error); },
      [finished = std::move(finished), outcome, error] {
        if (finished) finished(*outcome, *error);
      });
}

void StudioCalibrationBackend::cancel() {
  cancel_.cancel();
}

bool StudioCalibrationBackend::check_robot(RobotCheckFn done) {
  auto result = std::make_shared<RobotCheckResult>();
  return run_on_worker([result] { *result = check_sim_robot(); },
                       [done = std::move(done), result] {
                         if (done) done(*result);
                       });
}

AcceptedMapping StudioCalibrationBackend::accept() {
  if (busy_) throw ConfigError("a calibration stage is still running");
  const StoredCalibration stored = store_calibration(root_, catalog_, rig_, calibration_->report(),
                                                     scale_, MappingOrigin::StudioWizard);
  if (stored.verdict.passed()) catalog_.activate_mapping(stored.record.uid);
  return {stored.record.uid, stored.folder, stored.verdict};
}

void StudioCalibrationBackend::post(const CalibrationProgress& p) {
  // Per-episode events (a demo recorded, a replay linked) are always posted: the wizard counts
  // them.
  const bool important = p.sample || p.train_loss || p.val_loss || p.done == p.total ||
                         p.done <= 1 || p.unit == "episodes";
  const auto now = std::chrono::steady_clock::now();
  if (!important && now - last_post_ < std::chrono::milliseconds(kMinIntervalMs)) return;
  last_post_ = now;
  QMetaObject::invokeMethod(
      this,
      [this, p] {
        if (progress_) progress_(p);
      },
      Qt::QueuedConnection);
}

void StudioCalibrationBackend::work(const std::vector<CalibrationStep>& steps, StepOutcome& outcome,
                                    std::string& error) {
  const CalibrationProgressFn progress = [this](const CalibrationProgress& p) { post(p); };
  const CancelToken cancel = cancel_.token();
  try {
    if (run_calibration_steps(*calibration_, steps, progress, cancel) == StageResult::Cancelled)
      outcome = StepOutcome::Cancelled;
  } catch (const std::exception& e) {
    outcome = StepOutcome::Failed;
    error = e.what();
  }
}

}  // namespace seedumi::studio
