#pragma once
// The studio's CalibrationBackend over the calibration pipeline (app/pipelines/calibration):
// the session's stages and the robot check run on one worker thread; progress and results come
// back to the GUI thread as queued calls, so the wizard only ever sees the GUI thread. The
// session is touched by one thread at a time: the worker while busy(), the GUI otherwise.
// Accept stores P+ with the pipeline's one writer (store_calibration), as
// `seedumi calibrate all --save` does, and activates it in the catalog when it passes.
#include <QObject>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/pipelines/calibration/calibration_pipeline.hpp"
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
  const CalibrationOptions& options() const override { return session_->options(); }
  const CalibrationReport& report() const override { return session_->report(); }
  std::size_t rounds_done() const override { return session_->rounds_done(); }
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
  std::unique_ptr<CalibrationSession> session_;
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
