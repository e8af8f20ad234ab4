#pragma once
// The studio's CalibrationBackend over the calibration pipeline (app/pipelines/calibration):
// the wizard's steps run through run_calibration_steps, as `seedumi calibrate all` does, over
// the studio's catalog, so its babbling, demo and replay episodes are recorded there. The
// stages and the robot check run on one worker thread, with a catalog connection of their own
// (a Catalog belongs to one thread); progress and results come back to the GUI thread as queued
// calls, so the wizard only ever sees the GUI thread. The pipeline state is touched by one
// thread at a time: the worker while busy(), the GUI otherwise. Accept stores P+ with the
// pipeline's one writer (store_calibration), as `seedumi calibrate all --save` does, and
// activates it in the catalog when it passes.
#include <QObject>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/pipelines/calibration/catalog_calibration.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/mapping/calibration_backend.hpp"

namespace seedumi::studio {

class StudioCalibrationBackend final : public QObject, public CalibrationBackend {
  Q_OBJECT
 public:
  // catalog: the session's (GUI thread), where Accept registers the mapping; must outlive us.
  StudioCalibrationBackend(DataRoot root, Catalog& catalog, std::string rig,
                           QObject* parent = nullptr);
  ~StudioCalibrationBackend() override;  // cancels and joins a running worker

  const std::string& rig() const override { return rig_; }
  std::vector<std::string> calibration_objects() const override;
  bool reset(CalibrationScale scale, const CalibrationOptions& options) override;
  bool start(std::vector<CalibrationStep> steps, ProgressFn progress, FinishedFn finished) override;
  void cancel() override;
  bool busy() const override { return busy_; }
  const CalibrationOptions& options() const override { return calibration_->options(); }
  const CalibrationReport& report() const override { return calibration_->report(); }
  std::size_t rounds_done() const override { return calibration_->rounds_done(); }
  bool check_robot(RobotCheckFn done) override;
  AcceptedMapping accept() override;

 private:
  // Runs `job` on the worker; `done` then runs on the GUI thread once the worker has ended.
  bool run_on_worker(std::function<void()> job, std::function<void()> done);
  void work(const std::vector<CalibrationStep>& steps, StepOutcome& outcome, std::string& error);
  void post(const CalibrationProgress& p);

  DataRoot root_;
  Catalog& catalog_;
  std::string rig_;
  Catalog worker_catalog_;  // the same file; used by the worker only
  std::unique_ptr<CatalogCalibration> calibration_;
  CalibrationScale scale_ = CalibrationScale::Quick;
  ProgressFn progress_;  // read by the worker's queued posts, set before it starts
  std::thread worker_;
  CancelSource cancel_;
  bool busy_ = false;  // GUI thread only
  // Worker-side throttle: counters at most every kMinIntervalMs, every loss / sample / stage end.
  static constexpr int kMinIntervalMs = 25;
  std::chrono::steady_clock::time_point last_post_{};
};

}  // namespace seedumi::studio
