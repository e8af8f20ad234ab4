// HandSim::finger_clearance_m: distance queries through MuJoCo's collision
// pass. MuJoCo 2.2 has no distance function, but it reports a contact (with
// its signed distance) for any pair closer than the geoms' margin, so the
// object's margin is raised to the search distance for the query only.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <vector>

#include "drivers/sim/hand_sim.hpp"

namespace seedumi {

std::array<double, kFingerCount> HandSim::finger_clearance_m(const JointVector& q_rad,
                                                             double search_m, Phalanges phalanges) {
  std::array<double, kFingerCount> out{};
  out.fill(search_m);
  mjModel& m = *scene_.model;
  mjData& d = *scene_.data;
  const int object_geom = scene_.index.object_geom(object_);
  if (object_geom < 0) return out;
  const std::vector<double> saved_qpos(d.qpos, d.qpos + m.nq);
  const double saved_margin = m.geom_margin[object_geom];
  m.geom_margin[object_geom] = search_m;
  for (std::size_t j = 0; j < kJointCount; ++j) d.qpos[scene_.index.qpos_adr[j]] = q_rad[j];
  mj_fwdPosition(&m, &d);
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    const int other = c.geom1 == object_geom ? c.geom2 : (c.geom2 == object_geom ? c.geom1 : -1);
    if (other < 0) continue;
    const auto body = static_cast<std::size_t>(m.geom_bodyid[other]);
    const int finger = scene_.index.body_finger[body];
    if (finger < 0) continue;
    const int joint = scene_.index.body_joint[body];
    const bool distal =
        joint >= 0 && HandLayout::wuji().joint(static_cast<std::size_t>(joint)).joint_in_finger ==
                          kJointsPerFinger - 1;
    if (phalanges == Phalanges::Distal && !distal) continue;
    auto& best = out[static_cast<std::size_t>(finger)];
    best = std::min(best, static_cast<double>(c.dist));
  }
  m.geom_margin[object_geom] = saved_margin;
  std::copy(saved_qpos.begin(), saved_qpos.end(), d.qpos);
  mj_forward(&m, &d);
  return out;
}

}  // namespace seedumi
