#include "app/pipelines/calibration/calibration_pipeline.hpp"

#include <chrono>

namespace seedumi {

CalibrationReport run_calibration(const CalibrationOptions& o,
                                  const CalibrationProgressFn& progress,
                                  const CancelToken& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationSession session(o);
  bool done = session.babble(progress, cancel) == StageResult::Done &&
              session.fit_initial(progress, cancel) == StageResult::Done &&
              session.demonstrate(progress, cancel) == StageResult::Done;
  while (done && session.rounds_done() < o.refine_rounds)
    done = session.refine_round(progress, cancel) == StageResult::Done;
  done = done && session.evaluate(progress, cancel) == StageResult::Done;
  CalibrationReport report = session.report();
  report.cancelled = !done;
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace seedumi
