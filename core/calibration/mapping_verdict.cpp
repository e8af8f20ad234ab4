#include "core/calibration/mapping_verdict.hpp"

#include <cmath>
#include <cstdio>

#include "core/errors.hpp"

namespace seedumi {

namespace {

std::string figures(double plus_rad, double minus_rad) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "P+ %.4f rad vs P- %.4f rad RMSE", plus_rad, minus_rad);
  return buf;
}

// Why one scope (overall or one object) fails, or empty.
std::string scope_failure(const TrackingMetrics& minus, const TrackingMetrics& plus) {
  const double pc = plus.contact.overall_rmse_rad;
  const double pf = plus.free_space.overall_rmse_rad;
  const double mc = minus.contact.overall_rmse_rad;
  const double mf = minus.free_space.overall_rmse_rad;
  if (!std::isfinite(pc) || !std::isfinite(pf)) return "non-finite errors";
  if (std::isfinite(mc) && pc > mc) return "worse than P- under contact (" + figures(pc, mc) + ")";
  if (std::isfinite(mf) && pf > kFreeSpaceTolerance * mf)
    return "more than 10 % worse than P- in free space (" + figures(pf, mf) + ")";
  return {};
}

constexpr const char* kSplit = "on the held-out (validation) grasps";

}  // namespace

MappingVerdict judge_fine_tuned(const TrackingMetrics& p_minus, const TrackingMetrics& p_plus) {
  const std::string why = scope_failure(p_minus, p_plus);
  if (why.empty()) return {MappingValidation::Passed, {}, {}};
  return {MappingValidation::Failed, "P+ is " + why + " " + kSplit, {}};
}

MappingVerdict judge_fine_tuned(const MappingEvaluation& p_minus, const MappingEvaluation& p_plus) {
  MappingVerdict v = judge_fine_tuned(p_minus.overall, p_plus.overall);
  std::string objects;
  for (const auto& [object, minus] : p_minus.per_object) {
    const auto plus = p_plus.per_object.find(object);
    const std::string why =
        plus == p_plus.per_object.end() ? "not scored" : scope_failure(minus, plus->second);
    if (why.empty()) continue;
    v.failed_objects.push_back(object);
    objects += (objects.empty() ? "" : "; ") + object + ": " + why;
  }
  if (objects.empty()) return v;
  v.validation = MappingValidation::Failed;
  const std::string per_object = "P+ fails " + std::to_string(v.failed_objects.size()) +
                                 " calibration object(s) " + kSplit + ": " + objects;
  v.why = v.why.empty() ? per_object : v.why + "; " + per_object;
  return v;
}

MappingVerdict judge_report(const CalibrationReport& report) {
  const MappingEvaluation* minus = find_evaluation(report, "p_minus");
  const MappingEvaluation* plus = find_evaluation(report, "p_plus");
  if (minus == nullptr || plus == nullptr)
    throw ConfigError("calibration report has no held-out evaluation of P- and P+; run evaluate");
  return judge_fine_tuned(*minus, *plus);
}

}  // namespace seedumi
