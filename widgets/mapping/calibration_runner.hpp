#pragma once
// Runs the calibration session's stages off the GUI thread. One worker thread
// per start(); progress comes back to the GUI thread as queued calls (the
// session itself is only touched by one thread at a time: the worker while
// busy(), the GUI otherwise). Cancel stops within the current stage and keeps
// every earlier stage, so the page can run again.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include <QObject>
#include <QString>

#include "drivers/calibration/calibration_pipeline.hpp"

namespace seedumi {

enum class CalibrationStep : std::uint8_t {
  Babble,
  FitInitial,
  Demonstrate,
  RefineRound,
  Evaluate
};
enum class StepOutcome : std::uint8_t { Done, Cancelled, Failed };

class CalibrationRunner : public QObject {
  Q_OBJECT
 public:
  // ConfigError for bad options (from CalibrationSession).
  explicit CalibrationRunner(CalibrationOptions options, QObject* parent = nullptr);
  ~CalibrationRunner() override;  // cancels and joins a running worker

  // A fresh session (every stage undone). Only while idle; false when busy.
  bool reset(CalibrationOptions options);
  // Runs the steps in order on a worker thread; false when one is already running.
  bool start(std::vector<CalibrationStep> steps);
  void cancel();
  bool busy() const { return busy_; }
  // Only while idle (the worker owns it while busy).
  const CalibrationSession& session() const { return *session_; }

 signals:
  void progressed(const seedumi::CalibrationProgress& progress);
  // After the last step, the first cancelled or the first failed one; error says why it failed.
  void finished(seedumi::StepOutcome outcome, const QString& error);

 private:
  void work(std::vector<CalibrationStep> steps);
  void post(const CalibrationProgress& p);

  std::unique_ptr<CalibrationSession> session_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
  bool busy_ = false;
  // Worker-side throttle: counters at most every kMinIntervalMs, every loss / sample / stage end.
  static constexpr int kMinIntervalMs = 25;
  std::chrono::steady_clock::time_point last_post_{};
};

}  // namespace seedumi
