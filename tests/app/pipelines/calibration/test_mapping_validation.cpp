// The verdict the CLI and the wizard both record for a fine-tuned mapping.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/calibration/mapping_verdict.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

TrackingMetrics metrics(double free_rad, double contact_rad) {
  TrackingMetrics m;
  m.free_space.overall_rmse_rad = free_rad;
  m.contact.overall_rmse_rad = contact_rad;
  return m;
}

TEST(MappingValidation, BetterUnderContactAndNoWorseInFreeSpacePasses) {
  const MappingVerdict v = judge_fine_tuned(metrics(0.020, 0.023), metrics(0.010, 0.010));
  EXPECT_TRUE(v.passed());
  EXPECT_TRUE(v.why.empty());
  // Up to 10 % worse in free space is still a pass.
  EXPECT_TRUE(judge_fine_tuned(metrics(0.020, 0.023), metrics(0.0219, 0.015)).passed());
}

TEST(MappingValidation, WorseUnderContactFailsAndSaysByHowMuch) {
  const MappingVerdict v = judge_fine_tuned(metrics(0.020, 0.023), metrics(0.010, 0.025));
  EXPECT_FALSE(v.passed());
  EXPECT_NE(v.why.find("under contact"), std::string::npos) << v.why;
  EXPECT_NE(v.why.find("0.0250"), std::string::npos) << v.why;
}

TEST(MappingValidation, MoreThanTenPercentWorseInFreeSpaceFails) {
  const MappingVerdict v = judge_fine_tuned(metrics(0.020, 0.023), metrics(0.0225, 0.010));
  EXPECT_FALSE(v.passed());
  EXPECT_NE(v.why.find("free space"), std::string::npos) << v.why;
}

TEST(MappingValidation, NonFiniteErrorsFail) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(judge_fine_tuned(metrics(0.02, 0.02), metrics(nan, 0.01)).passed());
  EXPECT_FALSE(judge_fine_tuned(metrics(0.02, 0.02), metrics(0.01, nan)).passed());
}

// The overall mean can hide one object where P+ loses: that object alone refuses it, named.
TEST(MappingValidation, OneObjectWorseUnderContactFailsAndIsNamed) {
  MappingEvaluation minus{"p_minus", metrics(0.020, 0.040), {}};
  MappingEvaluation plus{"p_plus", metrics(0.019, 0.020), {}};
  minus.per_object = {{"rigid_block", metrics(0.02, 0.050)}, {"marker_pen", metrics(0.02, 0.020)}};
  plus.per_object = {{"rigid_block", metrics(0.02, 0.015)}, {"marker_pen", metrics(0.02, 0.026)}};
  const MappingVerdict v = judge_fine_tuned(minus, plus);
  EXPECT_FALSE(v.passed());
  EXPECT_EQ(v.failed_objects, std::vector<std::string>{"marker_pen"});
  EXPECT_NE(v.why.find("marker_pen: worse than P- under contact"), std::string::npos) << v.why;
  EXPECT_NE(v.why.find("0.0260"), std::string::npos) << v.why;
  EXPECT_EQ(v.why.find("rigid_block"), std::string::npos) << v.why;
  // The overall-only overload cannot see it.
  EXPECT_TRUE(judge_fine_tuned(minus.overall, plus.overall).passed());
  // Better on both objects: passes.
  plus.per_object.at("marker_pen") = metrics(0.02, 0.018);
  EXPECT_TRUE(judge_fine_tuned(minus, plus).passed());
  // An object P- was scored on but P+ was not is a failure too.
  plus.per_object.erase("marker_pen");
  EXPECT_EQ(judge_fine_tuned(minus, plus).failed_objects, std::vector<std::string>{"marker_pen"});
}

TEST(MappingValidation, OneObjectMuchWorseInFreeSpaceFails) {
  MappingEvaluation minus{
      "p_minus", metrics(0.020, 0.040), {{"sponge_block", metrics(0.02, 0.04)}}};
  MappingEvaluation plus{"p_plus", metrics(0.019, 0.020), {{"sponge_block", metrics(0.03, 0.02)}}};
  const MappingVerdict v = judge_fine_tuned(minus, plus);
  EXPECT_FALSE(v.passed());
  EXPECT_NE(v.why.find("sponge_block: more than 10 % worse than P- in free space"),
            std::string::npos)
      << v.why;
}

TEST(MappingValidation, AReportIsJudgedPerObject) {
  CalibrationReport r;
  r.mappings.push_back({"p_minus", metrics(0.02, 0.02), {{"rubber_ball", metrics(0.02, 0.02)}}});
  r.mappings.push_back({"p_plus", metrics(0.01, 0.01), {{"rubber_ball", metrics(0.02, 0.03)}}});
  const MappingVerdict v = judge_report(r);
  EXPECT_FALSE(v.passed());
  EXPECT_NE(v.why.find("rubber_ball"), std::string::npos) << v.why;
}

TEST(MappingValidation, AReportWithoutEvaluationIsAnError) {
  CalibrationReport r;
  EXPECT_THROW(judge_report(r), ConfigError);
  r.mappings.push_back({"p_minus", metrics(0.02, 0.02), {}});
  r.mappings.push_back({"p_plus", metrics(0.01, 0.01), {}});
  r.mappings.push_back({"polynomial", metrics(0.03, 0.03), {}});
  EXPECT_TRUE(judge_report(r).passed());
}

// The verdict judges the validation split only: the test split is for the report, scored once
// after every choice, and never decides (or rescues) a mapping.
TEST(MappingValidation, JudgedOnTheValidationSplitNotTheTest) {
  CalibrationReport r;
  MappingEvaluation minus{"p_minus", metrics(0.020, 0.040), {}};
  MappingEvaluation plus{"p_plus", metrics(0.019, 0.020), {}};
  minus.per_object = {{"rubber_ball", metrics(0.02, 0.040)}, {"sponge_block", metrics(0.02, 0.04)}};
  plus.per_object = {{"rubber_ball", metrics(0.02, 0.045)}, {"sponge_block", metrics(0.02, 0.01)}};
  MappingEvaluation test_plus = plus;
  test_plus.per_object.at("rubber_ball") = metrics(0.02, 0.010);
  r.mappings = {minus, plus};
  r.test_mappings = {minus, test_plus};
  // Worse on the rubber ball on validation: refused, the object named, whatever the test says.
  MappingVerdict v = judge_report(r);
  EXPECT_FALSE(v.passed());
  EXPECT_EQ(v.failed_objects, std::vector<std::string>{"rubber_ball"});
  EXPECT_NE(v.why.find("rubber_ball: worse than P- under contact"), std::string::npos) << v.why;
  EXPECT_NE(v.why.find("validation"), std::string::npos) << v.why;
  // Better on validation, worse on test: the verdict stands on validation.
  std::swap(r.mappings, r.test_mappings);
  EXPECT_TRUE(judge_report(r).passed());
  EXPECT_EQ(find_evaluation(r, "p_plus", DataSplit::Test)
                ->per_object.at("rubber_ball")
                .contact.overall_rmse_rad,
            0.045);
}

}  // namespace
}  // namespace seedumi
