#pragma once
// What the calibration wizard drives (and the Mapping panel hands it): the calibration
// pipeline's stages, the robot check and the pipeline's one mapping writer, behind one narrow
// interface of plain core types. The studio's implementation
// (app/studio/studio_calibration_backend.hpp) runs the pipeline on a worker thread; the widget
// tests use a fake that step() paces (tests/widgets/mapping/fake_calibration_backend.hpp).
//
// Thread rule: every call and every callback happen on the GUI thread. start() and
// check_robot() return at once; their callbacks follow later, never from inside the call.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/calibration/robot_check.hpp"

namespace seedumi {

// CalibrationStep: core/calibration/calibration_types.hpp.
enum class StepOutcome : std::uint8_t { Done = 1, Cancelled, Failed };

// What Accept stored: the mapping's uid and folder and the verdict that decided whether it was
// activated (passed) or stored as rejected (failed).
struct AcceptedMapping {
  std::string uid;
  std::filesystem::path folder;
  MappingVerdict verdict;
};

class CalibrationBackend {
 public:
  using ProgressFn = std::function<void(const CalibrationProgress&)>;
  using FinishedFn = std::function<void(StepOutcome, const std::string& error)>;
  using RobotCheckFn = std::function<void(const RobotCheckResult&)>;

  virtual ~CalibrationBackend() = default;
  virtual const std::string& rig() const = 0;
  // The calibration objects, as the catalog names them.
  virtual std::vector<std::string> calibration_objects() const = 0;

  // A fresh session (every stage undone) with `options`, made from `scale` (recorded with the
  // mapping). Throws ConfigError for bad options; false while busy.
  virtual bool reset(CalibrationScale scale, const CalibrationOptions& options) = 0;
  // Runs the steps in order; `progress` zero or more times, then `finished` exactly once (after
  // the last step, the first cancelled or the first failed one). False when already busy.
  virtual bool start(std::vector<CalibrationStep> steps, ProgressFn progress,
                     FinishedFn finished) = 0;
  // Stops within the current stage, keeping every earlier one. A no-op when idle.
  virtual void cancel() = 0;
  virtual bool busy() const = 0;
  // Only while idle.
  virtual const CalibrationOptions& options() const = 0;
  virtual const CalibrationReport& report() const = 0;
  virtual std::size_t rounds_done() const = 0;

  // The robot check on the rig's hand, off the GUI thread; `done` once. False when busy.
  virtual bool check_robot(RobotCheckFn done) = 0;
  // Stores the report's P+ through the pipeline's writer, judged by judge_report: a pass is
  // made the rig's active mapping, a fail is stored as rejected and never activated. Throws
  // seedumi::Error (nothing registered) when it cannot be stored.
  virtual AcceptedMapping accept() = 0;
};

}  // namespace seedumi
