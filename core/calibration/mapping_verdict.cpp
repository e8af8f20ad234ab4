#include "core/calibration/mapping_verdict.hpp"

#include <cmath>
#include <cstdio>

#include "core/errors.hpp"

namespace seedumi {

namespace {
MappingVerdict fail(const char* what, double plus_rad, double minus_rad) {
  char buf[192];
  std::snprintf(buf, sizeof buf, "%s (P+ %.4f rad vs P- %.4f rad RMSE)", what, plus_rad, minus_rad);
  return {MappingValidation::Failed, buf};
}
}  // namespace

MappingVerdict judge_fine_tuned(const TrackingMetrics& p_minus, const TrackingMetrics& p_plus) {
  const double pc = p_plus.contact.overall_rmse_rad;
  const double pf = p_plus.free_space.overall_rmse_rad;
  const double mc = p_minus.contact.overall_rmse_rad;
  const double mf = p_minus.free_space.overall_rmse_rad;
  if (!std::isfinite(pc) || !std::isfinite(pf))
    return {MappingValidation::Failed, "P+ has non-finite held-out errors"};
  if (std::isfinite(mc) && pc > mc)
    return fail("P+ tracks worse than P- under contact on the held-out grasps", pc, mc);
  if (std::isfinite(mf) && pf > kFreeSpaceTolerance * mf)
    return fail("P+ is more than 10 % worse than P- in free space on the held-out grasps", pf, mf);
  return {MappingValidation::Passed, {}};
}

MappingVerdict judge_report(const CalibrationReport& report) {
  const MappingEvaluation* minus = find_evaluation(report, "p_minus");
  const MappingEvaluation* plus = find_evaluation(report, "p_plus");
  if (minus == nullptr || plus == nullptr)
    throw ConfigError("calibration report has no held-out evaluation of P- and P+; run evaluate");
  return judge_fine_tuned(minus->overall, plus->overall);
}

}  // namespace seedumi
