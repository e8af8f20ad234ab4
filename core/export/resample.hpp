#pragma once
// Pure resampling of recorded streams onto export ticks, and the wrist pose
// representations a policy sees. No I/O and no state: the exporter
// (EpisodeSampler) and the live policy client both build their samples from
// these, so a trained policy and its rollout see the same numbers.
//
// Every function taking a time series requires its times to be strictly
// increasing (check once with require_strictly_increasing); values are
// row-major, `width` values per time. Times are TimeNs on one clock (the
// exporter uses episode-relative host time).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/time/clock.hpp"

namespace seedumi {

using Quaternion = std::array<double, 4>;  // w, x, y, z (Hamilton), unit length
using Vec3 = std::array<double, 3>;
using Rotation6d = std::array<double, 6>;
using Matrix3 = std::array<std::array<double, 3>, 3>;  // [row][column]

// A rigid pose: the wrist frame in the tracker's world frame (T265 odometry).
struct Pose {
  Vec3 position_m{};
  Quaternion orientation_wxyz{1.0, 0.0, 0.0, 0.0};
};

// ConfigError naming `what` unless t_ns[i] < t_ns[i + 1] for every i.
void require_strictly_increasing(std::span<const TimeNs> t_ns, std::string_view what);

// Tick k of a stream resampled at fps starting at t0: t0 + round(k * 1e9 / fps).
// Computed from k, never accumulated, so tick 9000 is as exact as tick 1.
TimeNs tick_time_ns(TimeNs t0_ns, std::int64_t k, double fps);

// The last index with t_ns[i] <= query_ns; nullopt when every time is later
// (or there is none). Sample-and-hold and "the frame shown at t" use this.
std::optional<std::size_t> index_at_or_before(std::span<const TimeNs> t_ns, TimeNs query_ns);

// Where query_ns falls: value = (1 - alpha) * row[lo] + alpha * row[hi].
// Clamped at the ends (lo == hi, alpha 0). Requires a non-empty series.
struct Bracket {
  std::size_t lo = 0;
  std::size_t hi = 0;
  double alpha = 0.0;
};
Bracket bracket_at(std::span<const TimeNs> t_ns, TimeNs query_ns);

// Linear interpolation of one row at query_ns into out (width values),
// clamped to the first / last row outside the series. A channel that is NaN
// in either bracketing row is NaN in the result (a faulted reading is never
// blended into a plausible value), except where the query hits a row exactly.
// ConfigError for an empty series or mismatched sizes.
void interpolate_linear(std::span<const TimeNs> t_ns, std::span<const double> values,
                        std::size_t width, TimeNs query_ns, std::span<double> out);
// The same at every query: queries.size() rows of width values.
std::vector<double> interpolate_linear(std::span<const TimeNs> t_ns, std::span<const double> values,
                                       std::size_t width, std::span<const TimeNs> queries_ns);

// Sample and hold: the row in effect at query_ns (the last at or before it),
// copied into out. Returns false (out untouched) before the first row: no
// value was in effect yet. Commands are held, not interpolated: the hand
// tracked the last target it was sent until the next one arrived.
bool sample_and_hold(std::span<const TimeNs> t_ns, std::span<const double> values,
                     std::size_t width, TimeNs query_ns, std::span<double> out);

// Quaternion algebra (wxyz).
Quaternion normalized(const Quaternion& q);  // ConfigError for a zero or non-finite quaternion
Quaternion conjugate(const Quaternion& q);
Quaternion multiply(const Quaternion& a, const Quaternion& b);  // a * b: b first, then a
Vec3 rotate(const Quaternion& q, const Vec3& v);
// Spherical interpolation on the shorter arc (q1 is negated when q0 . q1 < 0),
// normalised; alpha 0 gives q0, 1 gives q1 (or -q1).
Quaternion slerp(const Quaternion& q0, const Quaternion& q1, double alpha);

// Position linear, orientation slerp, clamped at the ends like interpolate_linear.
Pose interpolate_pose(const Pose& a, const Pose& b, double alpha);
Pose interpolate_pose(std::span<const TimeNs> t_ns, std::span<const Pose> poses, TimeNs query_ns);

// The frame that belongs to a tick: the last frame captured at or before it
// (the picture a live policy would have had). nullopt before the first frame.
std::optional<std::size_t> frame_index_at(std::span<const TimeNs> frame_t_ns, TimeNs tick_ns);

// Rotation representations.
Matrix3 rotation_matrix(const Quaternion& q);
Quaternion quaternion_from_matrix(const Matrix3& r);  // r orthonormal; w >= 0
// Rotation vector: unit axis times angle in [0, pi] (the quaternion's sign does not matter).
Vec3 axis_angle(const Quaternion& q);
Quaternion quaternion_from_axis_angle(const Vec3& rotvec_rad);
// Zhou et al. 2019 (On the Continuity of Rotation Representations): the first
// two columns of the rotation matrix, column after column:
// (R00, R10, R20, R01, R11, R21).
Rotation6d rot6d(const Quaternion& q);
// The inverse for predicted values (not exactly orthonormal): Gram-Schmidt on
// the two columns, third column their cross product. ConfigError when the
// columns are zero or parallel.
Quaternion quaternion_from_rot6d(const Rotation6d& r6);

// T_first^-1 * T_t: the pose in the frame of `first` (the first frame is then
// the identity). compose(first, relative_pose(first, t)) == t.
Pose relative_pose(const Pose& first, const Pose& pose);
Pose compose(const Pose& a, const Pose& b);  // a * b

}  // namespace seedumi
