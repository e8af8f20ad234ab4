#pragma once
// The one verdict on a fine-tuned mapping, shared by `seedumi calibrate all`, the staged
// commands and the studio's wizard so all record the same thing in the catalog. P+ passes when
// its errors on the held-out (validation) grasps are finite and, overall AND on every
// calibration object scored, it tracks no worse than P− under contact (where the method must
// help) and is within 10 % of P− in free space (where it must not hurt). One object where P+
// loses is enough to refuse it, and the reason names every such object: an overall mean can
// hide a mapping that memorised most objects and broke one. A model that fails is stored as
// rejected and never activated.
#include <string>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/catalog/catalog_types.hpp"
#include "core/mapping/metrics.hpp"

namespace seedumi {

inline constexpr double kFreeSpaceTolerance = 1.10;  // P+ free RMSE <= 1.1 x P−

struct MappingVerdict {
  MappingValidation validation = MappingValidation::Failed;
  std::string why;                          // empty when it passed
  std::vector<std::string> failed_objects;  // the objects named in `why`
  bool passed() const { return validation == MappingValidation::Passed; }
};

// The overall figures only (no per-object detail to check).
MappingVerdict judge_fine_tuned(const TrackingMetrics& p_minus, const TrackingMetrics& p_plus);
// Overall, then every object both evaluations scored (P−'s objects that P+ lacks fail too).
MappingVerdict judge_fine_tuned(const MappingEvaluation& p_minus, const MappingEvaluation& p_plus);

// The verdict on a finished report's P+ (per object). ConfigError when the report has no
// evaluation (the evaluate stage did not run).
MappingVerdict judge_report(const CalibrationReport& report);

}  // namespace seedumi
