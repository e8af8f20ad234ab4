#include "core/review/discrepancy.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace seedumi {

DiscrepancySeries discrepancy_series(const JointTrack& human, const JointTrack& robot,
                                     TimeNs duration_ns, TimeNs bin_ns) {
  if (bin_ns <= 0)
    throw ConfigError("discrepancy: bin width must be > 0 ns, got " + std::to_string(bin_ns));
  if (human.width != robot.width) {
    throw ConfigError("discrepancy: " + human.stream + " has " + std::to_string(human.width) +
                      " channels but " + robot.stream + " has " + std::to_string(robot.width));
  }
  DiscrepancySeries out;
  out.bin_ns = bin_ns;
  const TimeNs span_ns = std::max<TimeNs>(duration_ns, 1);
  const std::size_t bin_count = static_cast<std::size_t>((span_ns + bin_ns - 1) / bin_ns);
  out.bins.resize(bin_count);
  std::vector<double> sum_sq(bin_count, 0.0);
  for (std::size_t b = 0; b < bin_count; ++b)
    out.bins[b].t_begin_ns = static_cast<TimeNs>(b) * bin_ns;

  const std::size_t w = human.width;
  double total_sq = 0.0;
  std::size_t total_pairs = 0;
  std::size_t h = 0;  // the next human row not yet at or before the robot sample
  for (std::size_t r = 0; r < robot.rows(); ++r) {
    const TimeNs t = robot.t_ns[r];
    while (h < human.rows() && human.t_ns[h] <= t) ++h;
    if (h == 0 || t < 0 || t >= span_ns) continue;
    const float* hv = human.values_rad.data() + (h - 1) * w;
    const float* rv = robot.values_rad.data() + r * w;
    DiscrepancyBin& bin = out.bins[static_cast<std::size_t>(t / bin_ns)];
    double sq = 0.0;
    for (std::size_t j = 0; j < w; ++j) {
      const float d = std::fabs(hv[j] - rv[j]);
      sq += double(d) * double(d);
      if (d > bin.max_abs_rad) {
        bin.max_abs_rad = d;
        bin.worst_joint = j;
      }
    }
    sum_sq[static_cast<std::size_t>(t / bin_ns)] += sq;
    total_sq += sq;
    ++bin.pairs;
    ++total_pairs;
  }
  for (std::size_t b = 0; b < bin_count; ++b) {
    if (out.bins[b].pairs > 0) {
      out.bins[b].rms_rad =
          static_cast<float>(std::sqrt(sum_sq[b] / double(out.bins[b].pairs * w)));
    }
  }
  if (total_pairs > 0)
    out.overall_rms_rad = static_cast<float>(std::sqrt(total_sq / double(total_pairs * w)));
  return out;
}

std::optional<JointVector> discrepancy_at(const JointTrack& human, const JointTrack& robot,
                                          TimeNs t_ns) {
  const auto h = human.row_at_or_before(t_ns);
  const auto r = robot.row_at_or_before(t_ns);
  if (!h || !r) return std::nullopt;
  const JointVector hv = human.row(*h);
  const JointVector rv = robot.row(*r);
  JointVector out{};
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = std::fabs(hv[j] - rv[j]);
  return out;
}

}  // namespace seedumi
