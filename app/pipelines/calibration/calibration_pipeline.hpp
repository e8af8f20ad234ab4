#pragma once
// The end-to-end calibration pipeline on the offline sim rig (paper §4, M.1 + M.2):
// babbling -> f_θ0 (MLP on e_t ⊕ h_t) and the per-joint polynomial baseline -> human grasps per
// calibration object -> paired replay through f_θ0 -> forward model g_φ: (q, h) -> e_robot ->
// Eq. 1 fine-tuning -> P− / P+ / polynomial judged on held-out grasps (other seeds) by
// encoder-tracking RMSE, split free space / contact from the sim's ground truth.
#include <cstdint>
#include <memory>

#include "core/calibration/calibration_types.hpp"
#include "core/jobs/cancel_token.hpp"

namespace seedumi {

enum class StageResult : std::uint8_t { Done = 1, Cancelled };

// The pipeline one stage at a time, for the studio's wizard and for run_calibration: babble →
// fit_initial → demonstrate → refine_round (as often as wanted) → evaluate. Each stage may be
// cancelled (its partial result is dropped and it can be run again); calling one before the
// stages it needs is a ConfigError that says which comes first. One thread at a time.
class CalibrationSession {
 public:
  explicit CalibrationSession(CalibrationOptions options);  // ConfigError for bad options
  ~CalibrationSession();
  CalibrationSession(const CalibrationSession&) = delete;
  CalibrationSession& operator=(const CalibrationSession&) = delete;

  // DegenerateRunError when babbling left a joint unmoved.
  StageResult babble(const CalibrationProgressFn& progress = {}, const CancelToken& cancel = {});
  StageResult fit_initial(const CalibrationProgressFn& progress = {},
                          const CancelToken& cancel = {});
  StageResult demonstrate(const CalibrationProgressFn& progress = {},
                          const CancelToken& cancel = {});
  // One M.2 round: paired replay through the current mapping, g_φ, Eq. 1. Every round after the
  // first is preceded by scoring the current P+ on the held-out grasps (report().rounds).
  StageResult refine_round(const CalibrationProgressFn& progress = {},
                           const CancelToken& cancel = {});
  StageResult evaluate(const CalibrationProgressFn& progress = {}, const CancelToken& cancel = {});

  std::size_t rounds_done() const;
  const CalibrationOptions& options() const;
  const CalibrationReport& report() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// All stages with options.refine_rounds rounds. Throws ConfigError for bad options;
// DegenerateRunError when babbling left a joint unmoved. A set cancel flag stops within the
// current stage; the report says cancelled.
CalibrationReport run_calibration(const CalibrationOptions& options,
                                  const CalibrationProgressFn& progress = {},
                                  const CancelToken& cancel = {});

}  // namespace seedumi
