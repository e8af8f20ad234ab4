#include "core/export/resample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

void check_series(std::size_t times, std::size_t values, std::size_t width, std::size_t out) {
  if (times == 0) throw ConfigError("resample: the series has no rows");
  if (width == 0 || values != times * width)
    throw ConfigError("resample: " + std::to_string(values) + " values do not make " +
                      std::to_string(times) + " rows of " + std::to_string(width));
  if (out != width)
    throw ConfigError("resample: output holds " + std::to_string(out) + " values, rows have " +
                      std::to_string(width));
}

double dot(const Quaternion& a, const Quaternion& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

void require_strictly_increasing(std::span<const TimeNs> t_ns, std::string_view what) {
  for (std::size_t i = 1; i < t_ns.size(); ++i) {
    if (t_ns[i] <= t_ns[i - 1])
      throw ConfigError(std::string(what) + ": times must be strictly increasing; row " +
                        std::to_string(i) + " (" + std::to_string(t_ns[i]) + " ns) follows " +
                        std::to_string(t_ns[i - 1]) + " ns");
  }
}

TimeNs tick_time_ns(TimeNs t0_ns, std::int64_t k, double fps) {
  if (!(fps > 0.0)) throw ConfigError("resample: fps must be > 0");
  return t0_ns + static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / fps));
}

std::optional<std::size_t> index_at_or_before(std::span<const TimeNs> t_ns, TimeNs query_ns) {
  const auto it = std::upper_bound(t_ns.begin(), t_ns.end(), query_ns);
  if (it == t_ns.begin()) return std::nullopt;
  return static_cast<std::size_t>(it - t_ns.begin()) - 1;
}

Bracket bracket_at(std::span<const TimeNs> t_ns, TimeNs query_ns) {
  if (t_ns.empty()) throw ConfigError("resample: the series has no rows");
  if (query_ns <= t_ns.front()) return {0, 0, 0.0};
  const std::size_t last = t_ns.size() - 1;
  if (query_ns >= t_ns.back()) return {last, last, 0.0};
  const std::size_t lo = *index_at_or_before(t_ns, query_ns);
  if (t_ns[lo] == query_ns) return {lo, lo, 0.0};
  const double span = static_cast<double>(t_ns[lo + 1] - t_ns[lo]);
  return {lo, lo + 1, static_cast<double>(query_ns - t_ns[lo]) / span};
}

void interpolate_linear(std::span<const TimeNs> t_ns, std::span<const double> values,
                        std::size_t width, TimeNs query_ns, std::span<double> out) {
  check_series(t_ns.size(), values.size(), width, out.size());
  const Bracket b = bracket_at(t_ns, query_ns);
  const double* lo = values.data() + b.lo * width;
  const double* hi = values.data() + b.hi * width;
  for (std::size_t j = 0; j < width; ++j) {
    if (b.lo == b.hi) {
      out[j] = lo[j];
    } else if (std::isnan(lo[j]) || std::isnan(hi[j])) {
      out[j] = std::numeric_limits<double>::quiet_NaN();
    } else {
      out[j] = lo[j] + b.alpha * (hi[j] - lo[j]);
    }
  }
}

std::vector<double> interpolate_linear(std::span<const TimeNs> t_ns, std::span<const double> values,
                                       std::size_t width, std::span<const TimeNs> queries_ns) {
  std::vector<double> out(queries_ns.size() * width);
  for (std::size_t q = 0; q < queries_ns.size(); ++q) {
    interpolate_linear(t_ns, values, width, queries_ns[q],
                       std::span<double>(out.data() + q * width, width));
  }
  return out;
}

bool sample_and_hold(std::span<const TimeNs> t_ns, std::span<const double> values,
                     std::size_t width, TimeNs query_ns, std::span<double> out) {
  check_series(t_ns.size(), values.size(), width, out.size());
  const auto row = index_at_or_before(t_ns, query_ns);
  if (!row) return false;
  std::copy_n(values.data() + *row * width, width, out.begin());
  return true;
}

Quaternion normalized(const Quaternion& q) {
  const double n = std::sqrt(dot(q, q));
  if (!(n > 0.0) || !std::isfinite(n))
    throw ConfigError("quaternion (" + std::to_string(q[0]) + ", " + std::to_string(q[1]) + ", " +
                      std::to_string(q[2]) + ", " + std::to_string(q[3]) +
                      ") cannot be normalised");
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

Quaternion conjugate(const Quaternion& q) {
  return {q[0], -q[1], -q[2], -q[3]};
}

Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Vec3 rotate(const Quaternion& q, const Vec3& v) {
  const Matrix3 r = rotation_matrix(q);
  return {r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
          r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
          r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2]};
}

Quaternion slerp(const Quaternion& q0_in, const Quaternion& q1_in, double alpha) {
  const Quaternion q0 = normalized(q0_in);
  Quaternion q1 = normalized(q1_in);
  double d = dot(q0, q1);
  if (d < 0.0) {  // the shorter arc: q and -q are the same rotation
    for (double& c : q1) c = -c;
    d = -d;
  }
  Quaternion out{};
  // Nearly parallel: sin(theta) -> 0; a normalised lerp is exact to 1e-12 there.
  if (d > 1.0 - 1e-12) {
    for (std::size_t i = 0; i < 4; ++i) out[i] = q0[i] + alpha * (q1[i] - q0[i]);
    return normalized(out);
  }
  const double theta = std::acos(std::min(d, 1.0));
  const double s = std::sin(theta);
  const double w0 = std::sin((1.0 - alpha) * theta) / s;
  const double w1 = std::sin(alpha * theta) / s;
  for (std::size_t i = 0; i < 4; ++i) out[i] = w0 * q0[i] + w1 * q1[i];
  return normalized(out);
}

Pose interpolate_pose(const Pose& a, const Pose& b, double alpha) {
  Pose out;
  for (std::size_t i = 0; i < 3; ++i)
    out.position_m[i] = a.position_m[i] + alpha * (b.position_m[i] - a.position_m[i]);
  out.orientation_wxyz = slerp(a.orientation_wxyz, b.orientation_wxyz, alpha);
  return out;
}

Pose interpolate_pose(std::span<const TimeNs> t_ns, std::span<const Pose> poses, TimeNs query_ns) {
  if (t_ns.size() != poses.size())
    throw ConfigError("resample: " + std::to_string(t_ns.size()) + " times for " +
                      std::to_string(poses.size()) + " poses");
  const Bracket b = bracket_at(t_ns, query_ns);
  if (b.lo == b.hi) {
    Pose out = poses[b.lo];
    out.orientation_wxyz = normalized(out.orientation_wxyz);
    return out;
  }
  return interpolate_pose(poses[b.lo], poses[b.hi], b.alpha);
}

std::optional<std::size_t> frame_index_at(std::span<const TimeNs> frame_t_ns, TimeNs tick_ns) {
  return index_at_or_before(frame_t_ns, tick_ns);
}

Matrix3 rotation_matrix(const Quaternion& q_in) {
  const Quaternion q = normalized(q_in);
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

Quaternion quaternion_from_matrix(const Matrix3& r) {
  // Shepperd: pivot on the largest of w, x, y, z for accuracy near 180 degrees.
  const double trace = r[0][0] + r[1][1] + r[2][2];
  Quaternion q{};
  if (trace >= r[0][0] && trace >= r[1][1] && trace >= r[2][2]) {
    const double s = std::sqrt(1.0 + trace) * 2.0;  // 4w
    q = {0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s};
  } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
    const double s = std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2.0;  // 4x
    q = {(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s};
  } else if (r[1][1] >= r[2][2]) {
    const double s = std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2.0;  // 4y
    q = {(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s};
  } else {
    const double s = std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2.0;  // 4z
    q = {(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s};
  }
  if (q[0] < 0.0)
    for (double& c : q) c = -c;
  return normalized(q);
}

Vec3 axis_angle(const Quaternion& q_in) {
  Quaternion q = normalized(q_in);
  if (q[0] < 0.0)  // angle in [0, pi]
    for (double& c : q) c = -c;
  const double s = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  // Small angles: angle / s -> 2 / w; atan2 keeps full precision elsewhere.
  const double scale = s < 1e-12 ? 2.0 / q[0] : 2.0 * std::atan2(s, q[0]) / s;
  return {q[1] * scale, q[2] * scale, q[3] * scale};
}

Quaternion quaternion_from_axis_angle(const Vec3& r) {
  const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (angle < 1e-12) return normalized({1.0, 0.5 * r[0], 0.5 * r[1], 0.5 * r[2]});
  const double k = std::sin(0.5 * angle) / angle;
  return normalized({std::cos(0.5 * angle), r[0] * k, r[1] * k, r[2] * k});
}

Rotation6d rot6d(const Quaternion& q) {
  const Matrix3 r = rotation_matrix(q);
  return {r[0][0], r[1][0], r[2][0], r[0][1], r[1][1], r[2][1]};
}

Quaternion quaternion_from_rot6d(const Rotation6d& r6) {
  Vec3 a1{r6[0], r6[1], r6[2]};
  Vec3 a2{r6[3], r6[4], r6[5]};
  const auto norm = [](const Vec3& v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  };
  const double n1 = norm(a1);
  if (!(n1 > 1e-12)) throw ConfigError("rot6d: the first column is zero");
  for (double& c : a1) c /= n1;
  const double d = a1[0] * a2[0] + a1[1] * a2[1] + a1[2] * a2[2];
  for (std::size_t i = 0; i < 3; ++i) a2[i] -= d * a1[i];
  const double n2 = norm(a2);
  if (!(n2 > 1e-12)) throw ConfigError("rot6d: the two columns are parallel");
  for (double& c : a2) c /= n2;
  const Vec3 a3 = cross(a1, a2);
  const Matrix3 r{{{a1[0], a2[0], a3[0]}, {a1[1], a2[1], a3[1]}, {a1[2], a2[2], a3[2]}}};
  return quaternion_from_matrix(r);
}

Pose relative_pose(const Pose& first, const Pose& pose) {
  const Quaternion inv = conjugate(normalized(first.orientation_wxyz));
  const Vec3 d{pose.position_m[0] - first.position_m[0], pose.position_m[1] - first.position_m[1],
               pose.position_m[2] - first.position_m[2]};
  Pose out;
  out.position_m = rotate(inv, d);
  out.orientation_wxyz = normalized(multiply(inv, normalized(pose.orientation_wxyz)));
  return out;
}

Pose compose(const Pose& a, const Pose& b) {
  const Vec3 p = rotate(a.orientation_wxyz, b.position_m);
  Pose out;
  for (std::size_t i = 0; i < 3; ++i) out.position_m[i] = a.position_m[i] + p[i];
  out.orientation_wxyz =
      normalized(multiply(normalized(a.orientation_wxyz), normalized(b.orientation_wxyz)));
  return out;
}

}  // namespace seedumi
