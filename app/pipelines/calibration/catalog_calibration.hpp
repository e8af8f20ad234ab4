#pragma once
// The one calibration pipeline (paper §4, M.1 + M.2) over the catalog, for `calibrate all` and
// the studio's wizard alike: the stage commands' functions (catalog_stages.hpp) run in sequence,
//   babble      M.1 motor babbling, recorded as a babbling episode
//   fit         f_θ0 and the polynomial from that episode
//   demonstrate the sim operator's grasps, recorded as human_demo episodes: training grasps of
//               every object not left unseen, validation and test grasps of every object, each
//               split from its own seed range (seed_splits, never shared across runs)
//   refine      one M.2 round: the training demos replayed through the current mapping
//               (robot_replay episodes linked to them), g_φ on every round's replays plus
//               babbling, Eq. 1 on this round's; from round 2 the mapping it starts from is
//               scored on the held-out demos first (report().rounds[r].p_plus)
//   evaluate    P−, P+, the polynomial and the baselines replayed for the validation demos
//               (report().mappings: what the verdict judges), then once for the test demos
//               (report().test_mappings) and scored (encoder tracking, free space vs contact by
//               the human side's ground truth, per object)
// The run's two exoskeleton units come from exo_unit_seeds(options): the robot wears its unit
// while babbling and replaying, the sim operator its own.
// with one CalibrationProgress stream and one CancelToken. The models in progress are artifact
// folders under <data>/calibration/<run>/ (not catalog mappings: the replays name them
// "<run>.p_minus", "<run>.p_plus_r1", ...); only store_calibration registers the result.
// A cancelled stage leaves what it finished (complete episodes) and no half-written row
// (catalog_recording.hpp); it can be run again.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

enum class StageResult : std::uint8_t { Done = 1, Cancelled };

// The pipeline's state between stages: which episodes and models each stage made. Calling a
// stage before the ones it needs is a ConfigError that says which comes first. One thread at a
// time; `catalog` belongs to that thread while a stage runs.
class CatalogCalibration {
 public:
  // ConfigError for bad options (named as `calibrate all`'s flags say them) or a rig other
  // than the simulated one.
  CatalogCalibration(DataRoot root, Catalog& catalog, std::string rig, CalibrationOptions options);
  ~CatalogCalibration();
  CatalogCalibration(const CatalogCalibration&) = delete;
  CatalogCalibration& operator=(const CatalogCalibration&) = delete;

  // DegenerateRunError when babbling left a joint unmoved (nothing recorded).
  StageResult babble(const CalibrationProgressFn& progress = {}, const CancelToken& cancel = {});
  StageResult fit_initial(const CalibrationProgressFn& progress = {},
                          const CancelToken& cancel = {});
  StageResult demonstrate(const CalibrationProgressFn& progress = {},
                          const CancelToken& cancel = {});
  StageResult refine_round(const CalibrationProgressFn& progress = {},
                           const CancelToken& cancel = {});
  StageResult evaluate(const CalibrationProgressFn& progress = {}, const CancelToken& cancel = {});
  StageResult run(CalibrationStep step, const CalibrationProgressFn& progress = {},
                  const CancelToken& cancel = {});

  std::size_t rounds_done() const;
  const CalibrationOptions& options() const;
  const CalibrationReport& report() const;
  const std::string& run_id() const;  // names <data>/calibration/<run>/ and the models' uids
  std::filesystem::path work_folder() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Every step of a full run: babble, fit, demonstrate, options.refine_rounds rounds, evaluate.
std::vector<CalibrationStep> all_calibration_steps(const CalibrationOptions& options);

// The one sequencing of the stages: `steps` in order on `calibration`, stopping at the first
// cancelled one. Both `calibrate all` (all_calibration_steps) and the wizard (a page's steps)
// run through here.
StageResult run_calibration_steps(CatalogCalibration& calibration,
                                  const std::vector<CalibrationStep>& steps,
                                  const CalibrationProgressFn& progress = {},
                                  const CancelToken& cancel = {});

// A whole run into `catalog` (what `calibrate all` does): the report, cancelled when a stage
// was, with its wall time. Throws what the stages throw.
CalibrationReport run_calibration_over_catalog(const DataRoot& root, Catalog& catalog,
                                               const std::string& rig,
                                               const CalibrationOptions& options,
                                               const CalibrationProgressFn& progress = {},
                                               const CancelToken& cancel = {});

}  // namespace seedumi
