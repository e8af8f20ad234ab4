#include "drivers/sim/grasp_solver.hpp"

#include <algorithm>

namespace seedumi {
namespace {

// Each used finger's closing direction: the tables' pre-shape-to-contact
// motion, which is the grasp type's motor programme (it does not depend on
// where the object is).
JointVector closing_direction(GraspType type) {
  const JointVector contact = contact_posture(type);
  const JointVector preshape = preshape_posture(type);
  JointVector dir{};
  for (std::size_t j = 0; j < kJointCount; ++j) dir[j] = contact[j] - preshape[j];
  return dir;
}

JointVector posture_at(const JointVector& preshape, const JointVector& dir,
                       const std::array<double, kFingerCount>& closure,
                       const std::array<bool, kFingerCount>& used) {
  JointVector q = preshape;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto f = static_cast<std::size_t>(HandLayout::wuji().joint(j).finger);
    if (used[f]) q[j] += closure[f] * dir[j];
  }
  return HandLayout::wuji().clamp(q);
}

// Uninvolved fingers: from the draw's posture, open further toward relaxed
// and then straight until no phalanx is within start_clearance_m of the
// object (the tables lift them clear of the pen the same way).
void lift_idle_fingers(HandSim& hand, const GraspDraw& draw, JointVector& q,
                       const ContactSolveOptions& o) {
  const auto used = grasp_fingers(draw.type);
  const JointVector tucked = contact_posture(draw.type);
  const JointVector relaxed = relaxed_posture();
  std::array<double, kFingerCount> open = draw.idle_open;
  for (int round = 0; round <= 20; ++round) {
    const auto clear = hand.finger_clearance_m(q, o.search_m, HandSim::Phalanges::All);
    bool all = true;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      if (used[f] || clear[f] >= o.start_clearance_m || open[f] >= 2.0) continue;
      all = false;
      open[f] = std::min(2.0, open[f] + 0.1);
      for (std::size_t i = 0; i < kJointsPerFinger; ++i) {
        const std::size_t j = f * kJointsPerFinger + i;
        const double base = open[f] <= 1.0 ? tucked[j] + open[f] * (relaxed[j] - tucked[j])
                                           : relaxed[j] * (2.0 - open[f]);
        q[j] = base + draw.idle_offset_rad[j];
      }
    }
    q = HandLayout::wuji().clamp(q);
    if (all) break;
  }
}

}  // namespace

ContactSolve solve_contact_posture(HandSim& hand, GraspType type, const JointVector& preshape_rad,
                                   const ContactSolveOptions& o) {
  const auto used = grasp_fingers(type);
  const JointVector dir = closing_direction(type);
  ContactSolve out;
  // Fingers move independently (each clearance depends only on its own
  // chain), so all of them march together and each keeps its own bracket.
  std::array<double, kFingerCount> lo{}, hi{}, s{}, start{};
  std::array<bool, kFingerCount> bracketed{};
  // A pre-shape that starts in the object (another type's programme on this
  // object) opens back along the closing direction until it is clear.
  for (double back = 0.0; back <= o.max_back_off + 1e-9; back += o.march_step) {
    const auto clear = hand.finger_clearance_m(posture_at(preshape_rad, dir, start, used),
                                               o.search_m, HandSim::Phalanges::All);
    bool all = true;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      if (!used[f] || clear[f] >= o.start_clearance_m) continue;
      start[f] = -back - o.march_step;
      all = false;
    }
    if (all) break;
  }
  for (double step = 0.0; step <= o.max_closure + o.max_back_off + 1e-9; step += o.march_step) {
    for (std::size_t f = 0; f < kFingerCount; ++f)
      s[f] = bracketed[f] ? hi[f] : std::min(start[f] + step, o.max_closure);
    const auto clearance =
        hand.finger_clearance_m(posture_at(preshape_rad, dir, s, used), o.search_m);
    bool all = true;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      if (!used[f] || bracketed[f]) continue;
      if (clearance[f] <= o.pad_gap_m) {
        bracketed[f] = true;
        hi[f] = s[f];
        lo[f] = std::max(start[f], s[f] - o.march_step);
      } else {
        all = false;
      }
    }
    if (all) break;
  }
  for (int i = 0; i < o.bisections; ++i) {
    for (std::size_t f = 0; f < kFingerCount; ++f)
      s[f] = bracketed[f] ? 0.5 * (lo[f] + hi[f]) : 1.0;
    const auto clearance =
        hand.finger_clearance_m(posture_at(preshape_rad, dir, s, used), o.search_m);
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      if (!bracketed[f] || hi[f] == start[f]) continue;
      (clearance[f] <= o.pad_gap_m ? hi[f] : lo[f]) = s[f];
    }
  }
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    out.touched[f] = used[f] && bracketed[f];
    out.closure[f] = !used[f] ? 0.0 : (bracketed[f] ? hi[f] : std::max(1.0, start[f]));
  }
  out.preshape_rad = posture_at(preshape_rad, dir, start, used);
  out.contact_rad = posture_at(preshape_rad, dir, out.closure, used);
  return out;
}

GraspPostures solved_postures(HandSim& hand, const GraspDraw& draw, const ContactSolveOptions& o) {
  GraspPostures p = table_postures(draw);
  const ContactSolve solve = solve_contact_posture(hand, draw.type, p.preshape_rad, o);
  p.preshape_rad = solve.preshape_rad;
  p.contact_rad = solve.contact_rad;
  lift_idle_fingers(hand, draw, p.contact_rad, o);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto f = static_cast<std::size_t>(HandLayout::wuji().joint(j).finger);
    if (!grasp_fingers(draw.type)[f]) p.preshape_rad[j] = p.contact_rad[j];
  }
  const JointVector delta = closure_delta(draw.type);
  const auto used = grasp_fingers(draw.type);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto f = static_cast<std::size_t>(HandLayout::wuji().joint(j).finger);
    // Uninvolved fingers keep the one posture the draw gave them.
    p.closed_rad[j] =
        used[f] ? p.contact_rad[j] + std::max(draw.squeeze, 0.0) * delta[j] : p.contact_rad[j];
  }
  p.closed_rad = HandLayout::wuji().clamp(p.closed_rad);
  return p;
}

}  // namespace seedumi
