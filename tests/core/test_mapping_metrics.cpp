#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "core/mapping/metrics.hpp"

using namespace seedumi;

TEST(MappingMetrics, ExactErrorsSplitByContact) {
  // Joint 0: errors +0.01, -0.03, +0.02, 0; samples 2 and 3 in contact.
  std::vector<JointVector> human(4, JointVector{});
  std::vector<JointVector> robot(4, JointVector{});
  const double err[] = {0.01, -0.03, 0.02, 0.0};
  for (std::size_t i = 0; i < 4; ++i) robot[i][0] = err[i];
  robot[3][1] = std::numeric_limits<double>::quiet_NaN();  // skipped
  const std::vector<std::uint8_t> contact = {0, 0, 1, 1};
  const TrackingMetrics m =
      tracking_metrics(human, robot, contact, {.sample_period_s = 0.001, .max_lag_s = 0.001});
  EXPECT_NEAR(m.all.rmse_rad[0], std::sqrt((1e-4 + 9e-4 + 4e-4) / 4.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.all.max_abs_rad[0], 0.03);
  EXPECT_NEAR(m.free_space.rmse_rad[0], std::sqrt((1e-4 + 9e-4) / 2.0), 1e-12);
  EXPECT_NEAR(m.contact.rmse_rad[0], std::sqrt(4e-4 / 2.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.contact.max_abs_rad[0], 0.02);
  EXPECT_EQ(m.all.samples[1], 3U);
  EXPECT_EQ(m.all.overall_samples, 4U * kJointCount - 1U);
  EXPECT_NEAR(m.all.overall_rmse_rad, std::sqrt(14e-4 / static_cast<double>(4 * kJointCount - 1)),
              1e-12);
  EXPECT_EQ(m.free_space.overall_samples + m.contact.overall_samples, m.all.overall_samples);
}

TEST(MappingMetrics, LagFromCrossCorrelation) {
  // The robot trace is the human trace delayed by 37 ms (joint j: 37 + j ms);
  // the motion is low-passed noise (a broadband, non-periodic signal).
  const std::size_t n = 3000;
  const std::size_t pad = 100;
  std::vector<JointVector> human(n);
  std::vector<JointVector> robot(n);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    std::vector<double> x(n + pad);
    double v = 0.0;
    double p = 0.0;
    for (double& xi : x) {
      v = 0.97 * v + 0.03 * noise(rng);
      p = 0.9 * p + 0.1 * v;
      xi = p;
    }
    for (std::size_t i = 0; i < n; ++i) {
      human[i][j] = x[i + pad];
      robot[i][j] = x[i + pad - (37 + j)];
    }
  }
  const TrackingMetrics m = tracking_metrics(human, robot);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    ASSERT_TRUE(m.lag.valid[j]);
    EXPECT_NEAR(m.lag.lag_s[j], 0.001 * static_cast<double>(37 + j), 1e-9) << j;
    EXPECT_GT(m.lag.peak_correlation[j], 0.99);
  }
  // Swapped roles: the lag changes sign.
  const TrackingMetrics swapped = tracking_metrics(robot, human);
  EXPECT_NEAR(swapped.lag.lag_s[0], -0.037, 1e-9);
  const nlohmann::json j = to_json(m);
  EXPECT_EQ(j["format"], "seedumi.tracking_metrics");
  EXPECT_NEAR(j["lag"]["index_pip"]["lag_s"].get<double>(), 0.043, 1e-9);
  EXPECT_TRUE(j["free_space"]["joints"].contains("little_dip"));
}

TEST(MappingMetrics, FlatTraceHasNoLagAndBadInputsThrow) {
  std::vector<JointVector> flat(100, JointVector{});
  const TrackingMetrics m = tracking_metrics(flat, flat);
  EXPECT_FALSE(m.lag.valid[0]);
  EXPECT_DOUBLE_EQ(m.all.overall_rmse_rad, 0.0);
  std::vector<JointVector> shorter(99, JointVector{});
  EXPECT_THROW(tracking_metrics(flat, shorter), ConfigError);
  const std::vector<std::uint8_t> flags(3, 0);
  EXPECT_THROW(tracking_metrics(flat, flat, flags), ConfigError);
}

TEST(MappingMetrics, HoldAndMovingSplitAndContactExcess) {
  // Joint 0: free errors 0.03, 0.04 (rms sqrt(12.5e-4)); contact errors 0.05, 0.05 (rms 0.05).
  std::vector<JointVector> human(4, JointVector{});
  std::vector<JointVector> robot(4, JointVector{});
  const double err[] = {0.03, 0.04, 0.05, 0.05};
  for (std::size_t i = 0; i < 4; ++i) robot[i][0] = err[i];
  const std::vector<std::uint8_t> contact = {0, 0, 1, 1};
  const std::vector<std::uint8_t> hold = {0, 1, 1, 0};
  const TrackingMetrics m = tracking_metrics(human, robot, contact, {}, hold);
  EXPECT_NEAR(m.hold.rmse_rad[0], std::sqrt((16e-4 + 25e-4) / 2.0), 1e-12);
  EXPECT_NEAR(m.moving.rmse_rad[0], std::sqrt((9e-4 + 25e-4) / 2.0), 1e-12);
  EXPECT_EQ(m.hold.overall_samples + m.moving.overall_samples, m.all.overall_samples);
  // sqrt(contact^2 - free^2) = sqrt(25e-4 - 12.5e-4).
  EXPECT_NEAR(m.contact_excess.rad[0], std::sqrt(12.5e-4), 1e-12);
  EXPECT_DOUBLE_EQ(m.contact_excess.rad[1], 0.0);  // no error anywhere on joint 1
  EXPECT_NEAR(m.contact_excess.overall_rad,
              contact_excess_rad(m.contact.overall_rmse_rad, m.free_space.overall_rmse_rad), 1e-15);
  // Contact better than free space adds no excess (not a negative one).
  EXPECT_DOUBLE_EQ(contact_excess_rad(0.01, 0.02), 0.0);
  EXPECT_THROW(tracking_metrics(human, robot, contact, {}, std::vector<std::uint8_t>(3, 0)),
               ConfigError);
}

TEST(MappingMetrics, HoldFlagsComeFromTheHumanEncodersAlone) {
  // 1 kHz: joint 3 ramps at 1 rad/s for 0.5 s, then holds still (with a 2 mrad, 10 Hz tremor)
  // for 0.5 s, then ramps back.
  const std::size_t n = 1500;
  std::vector<double> t(n);
  std::vector<JointVector> human(n, JointVector{});
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    const double ramp = t[i] < 0.5 ? t[i] : (t[i] < 1.0 ? 0.5 : 0.5 - (t[i] - 1.0));
    human[i][3] = ramp + 0.002 * std::sin(2.0 * M_PI * 10.0 * t[i]);
  }
  const std::vector<std::uint8_t> hold = hold_flags(t, human);
  ASSERT_EQ(hold.size(), n);
  EXPECT_EQ(hold[250], 0U);   // ramping
  EXPECT_EQ(hold[750], 1U);   // holding, tremor and all
  EXPECT_EQ(hold[1250], 0U);  // ramping back
  // A window that straddles the ramp's end is partly moving: the rule needs the whole window
  // below the speed limit (0.05 s of 1 rad/s over a 0.1 s window is 0.5 rad/s).
  EXPECT_EQ(hold[500], 0U);
  EXPECT_THROW(hold_flags(std::vector<double>{0.0, 0.0}, std::vector<JointVector>(2)), ConfigError);
  EXPECT_THROW(hold_flags(std::vector<double>{0.0}, std::vector<JointVector>(2)), ConfigError);
  EXPECT_THROW(hold_flags(t, human, {.window_s = 0.0, .max_speed_rad_s = 0.2}), ConfigError);
}
