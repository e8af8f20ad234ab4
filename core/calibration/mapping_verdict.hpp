#pragma once
// The one verdict on a fine-tuned mapping, shared by `seedumi calibrate all`, the staged
// commands and the studio's wizard so all record the same thing in the catalog: P+ passes when
// its held-out errors are finite, it tracks no worse than P− under contact (where the method
// must help) and it is within 10 % of P− in free space (where it must not hurt). A model that
// fails is stored as rejected and never activated.
#include <string>

#include "core/calibration/calibration_types.hpp"
#include "core/catalog/catalog_types.hpp"
#include "core/mapping/metrics.hpp"

namespace seedumi {

inline constexpr double kFreeSpaceTolerance = 1.10;  // P+ free RMSE <= 1.1 x P−

struct MappingVerdict {
  MappingValidation validation = MappingValidation::Failed;
  std::string why;  // empty when it passed
  bool passed() const { return validation == MappingValidation::Passed; }
};

MappingVerdict judge_fine_tuned(const TrackingMetrics& p_minus, const TrackingMetrics& p_plus);

// The verdict on a finished report's P+. ConfigError when the report has no evaluation (the
// evaluate stage did not run).
MappingVerdict judge_report(const CalibrationReport& report);

}  // namespace seedumi
