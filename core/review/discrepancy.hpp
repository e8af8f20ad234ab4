#pragma once
// |human - robot| over an episode, for the review's discrepancy plot: the
// human-worn unit of a demonstration against the robot-worn unit of a replay
// of it (or of the same episode). Each robot sample is paired with the last
// human sample at or before it, both on their own episode-relative clock.
#include <cstddef>
#include <vector>

#include "core/review/review_episode.hpp"

namespace seedumi {

struct DiscrepancyBin {
  TimeNs t_begin_ns = 0;        // [t_begin_ns, t_begin_ns + bin width)
  std::size_t pairs = 0;        // 0: no sample pair in this bin (a gap)
  float rms_rad = 0.0f;         // RMS over the joints and the pairs of the bin
  float max_abs_rad = 0.0f;     // largest |human - robot| of any joint in the bin
  std::size_t worst_joint = 0;  // the joint of max_abs_rad
};

struct DiscrepancySeries {
  TimeNs bin_ns = 0;
  std::vector<DiscrepancyBin> bins;  // covering [0, duration)
  float overall_rms_rad = 0.0f;
};

// ConfigError for bin_ns <= 0 or tracks of different widths. Linear in the rows.
DiscrepancySeries discrepancy_series(const JointTrack& human, const JointTrack& robot,
                                     TimeNs duration_ns, TimeNs bin_ns);

// |human - robot| per joint at t_ns (the last sample of each at or before it);
// nullopt when either has no sample yet.
std::optional<JointVector> discrepancy_at(const JointTrack& human, const JointTrack& robot,
                                          TimeNs t_ns);

}  // namespace seedumi
