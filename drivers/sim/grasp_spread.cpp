#include "drivers/sim/grasp_spread.hpp"

#include <algorithm>
#include <limits>

namespace seedumi {

GraspOutcome grasp_outcome(const HumanTrace& trace) {
  GraspOutcome out;
  out.type = trace.draw.type;
  out.squeeze = trace.draw.squeeze;
  const HumanSample* hold_end = nullptr;
  for (const HumanSample& s : trace.samples) {
    if (out.contact_onset_s < 0.0 && s.contact.any()) out.contact_onset_s = s.t_s;
    if (s.phase == MotionPhase::Hold) hold_end = &s;
  }
  if (!hold_end) return out;
  out.hold_position_rad = hold_end->position_rad;
  for (bool in : hold_end->contact.finger_in_contact) out.fingers_in_contact += in ? 1 : 0;
  return out;
}

GraspSpread grasp_spread(const std::vector<GraspOutcome>& outcomes) {
  GraspSpread s;
  s.grasps = outcomes.size();
  if (outcomes.empty()) return s;
  double onset_min = std::numeric_limits<double>::infinity();
  double onset_max = -onset_min;
  JointVector lo = outcomes.front().hold_position_rad;
  JointVector hi = lo;
  std::size_t two = 0, none = 0;
  for (const GraspOutcome& o : outcomes) {
    ++s.types[std::string(grasp_type_name(o.type))];
    if (o.contact_onset_s < 0.0) {
      ++none;
    } else {
      onset_min = std::min(onset_min, o.contact_onset_s);
      onset_max = std::max(onset_max, o.contact_onset_s);
    }
    if (o.fingers_in_contact >= 2) ++two;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      lo[j] = std::min(lo[j], o.hold_position_rad[j]);
      hi[j] = std::max(hi[j], o.hold_position_rad[j]);
    }
  }
  if (none < outcomes.size()) {
    s.onset_min_s = onset_min;
    s.onset_max_s = onset_max;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    s.hold_range_mean_rad += (hi[j] - lo[j]) / static_cast<double>(kJointCount);
    s.hold_range_max_rad = std::max(s.hold_range_max_rad, hi[j] - lo[j]);
  }
  const auto n = static_cast<double>(outcomes.size());
  s.two_finger_fraction = static_cast<double>(two) / n;
  s.no_contact_fraction = static_cast<double>(none) / n;
  return s;
}

std::vector<GraspOutcome> run_grasps(SimHuman& human, const GraspIntent& intent, SimObject object,
                                     std::uint64_t first_seed, std::size_t count) {
  std::vector<GraspOutcome> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(grasp_outcome(human.run(intent, object, first_seed + i)));
  return out;
}

}  // namespace seedumi
