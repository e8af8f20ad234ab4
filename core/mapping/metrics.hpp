#pragma once
// How well the robot-side encoder trace tracks the human-side one (the
// quantity the mapping is judged by, paper §4 Eq. 1's first term): RMSE and
// max error per joint and overall, split into free-space and contact samples
// and into hold (quasi-static) and moving samples, the contact-excess error
// sqrt(max(0, contact^2 - free^2)) (what contact adds on top of the free-space
// error), and the per-joint lag from the peak of the cross-correlation of the
// two traces' first differences (velocities). The caller supplies the flags;
// they must not depend on the mapping being scored, so every mapping is judged
// on the same rows (hold_flags below reads the human encoders only).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "core/hand/hand_layout.hpp"

namespace seedumi {

struct TrackingErrorStats {
  JointVector rmse_rad{};
  JointVector max_abs_rad{};
  std::array<std::size_t, kJointCount> samples{};  // finite pairs used per joint
  double overall_rmse_rad = 0.0;                   // over every finite (sample, joint) pair
  double overall_max_abs_rad = 0.0;
  std::size_t overall_samples = 0;
};

struct LagEstimate {
  JointVector lag_s{};                    // > 0: the robot trace is behind the human trace
  JointVector peak_correlation{};         // normalised cross-correlation at the peak
  std::array<bool, kJointCount> valid{};  // false where a trace is flat or too short
};

// sqrt(max(0, contact_rmse^2 - free_rmse^2)) per joint and overall: 0 where
// contact adds nothing (or there is no contact or no free-space sample).
struct ContactExcess {
  JointVector rad{};
  double overall_rad = 0.0;
};
double contact_excess_rad(double contact_rmse_rad, double free_rmse_rad);

struct TrackingMetrics {
  TrackingErrorStats all;
  TrackingErrorStats free_space;  // samples whose contact flag is 0
  TrackingErrorStats contact;     // samples whose contact flag is 1
  TrackingErrorStats hold;        // samples whose hold flag is 1 (none without hold flags)
  TrackingErrorStats moving;      // the others
  ContactExcess contact_excess;
  LagEstimate lag;
  double sample_period_s = 0.001;
  double max_lag_s = 0.2;
};

struct TrackingMetricsOptions {
  double sample_period_s = 0.001;  // both traces on the same regular time base
  double max_lag_s = 0.2;          // lags searched in [-max, +max]
};

// human and robot must be the same length (ConfigError otherwise); contact is
// empty (every sample free space) or one flag per sample, hold likewise (empty:
// every sample moving). Non-finite values are skipped (error stats) or give a
// zero difference (lag).
TrackingMetrics tracking_metrics(std::span<const JointVector> human_rad,
                                 std::span<const JointVector> robot_rad,
                                 std::span<const std::uint8_t> contact = {},
                                 const TrackingMetricsOptions& options = {},
                                 std::span<const std::uint8_t> hold = {});

// The hold phase from the human encoders alone: a sample is quasi-static when,
// on every joint, the reading moved less than max_speed x window over the
// window centred on it (a centred difference smooths the ~3 mrad tremor and
// the 14-bit steps out). Samples nearer an end than half a window use the part
// of the window that exists.
struct HoldRule {
  double window_s = 0.1;
  double max_speed_rad_s = 0.2;
};
// t_s strictly increasing, one per sample (ConfigError otherwise). Non-finite
// readings count as not moving on that joint.
std::vector<std::uint8_t> hold_flags(std::span<const double> t_s,
                                     std::span<const JointVector> human_rad,
                                     const HoldRule& rule = {});
nlohmann::json to_json(const HoldRule& rule);

nlohmann::json to_json(const TrackingErrorStats& stats);
nlohmann::json to_json(const TrackingMetrics& metrics);

}  // namespace seedumi
