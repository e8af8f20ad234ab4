// What a seed draws for one grasp in Randomised mode, and the table postures
// with those perturbations applied.
#include <algorithm>
#include <random>

#include "drivers/sim/grasp_intent.hpp"

namespace seedumi {
namespace {

// Its own stream: drawing the variety must not shift the timing draws that
// Fixed plans (and every recorded Fixed result) depend on.
constexpr std::uint64_t kVarietyStream = 0x5EEDA11C0FFEEull;

constexpr std::array<std::string_view, 2> kVarietyNames{"fixed", "randomised"};

bool is_abduction(const JointInfo& info) {
  return info.finger != Finger::Thumb && info.joint_in_finger == 1;
}

}  // namespace

std::string_view grasp_variety_name(GraspVariety variety) {
  return kVarietyNames.at(static_cast<std::size_t>(variety));
}

std::optional<GraspVariety> grasp_variety_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kVarietyNames.size(); ++i) {
    if (kVarietyNames[i] == name) return static_cast<GraspVariety>(i);
  }
  return std::nullopt;
}

GraspDraw draw_grasp(const GraspIntent& intent, std::uint64_t seed) {
  GraspDraw draw;
  draw.type = intent.type;
  draw.squeeze = intent.squeeze;
  if (intent.variety == GraspVariety::Fixed) return draw;
  const GraspRanges& r = intent.ranges;
  std::mt19937_64 rng(seed ^ kVarietyStream);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  GraspOption option{intent.type};
  if (!intent.grasp_types.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, intent.grasp_types.size() - 1);
    option = intent.grasp_types[pick(rng)];
  }
  draw.type = option.type;
  draw.squeeze = option.squeeze_min + (option.squeeze_max - option.squeeze_min) * fraction(rng);
  for (std::size_t k = 0; k < 3; ++k) {
    draw.approach.offset_m[k] = r.approach_offset_m * unit(rng);
    draw.approach.rotation_rad[k] = r.approach_angle_rad * unit(rng);
  }
  const auto used = grasp_fingers(draw.type);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    const double u = unit(rng);
    if (used[static_cast<std::size_t>(info.finger)]) {
      draw.contact_offset_rad[j] =
          r.contact_jitter_rad * u * (is_abduction(info) ? 1.0 / 3.0 : 1.0);
    } else {
      draw.idle_offset_rad[j] = r.idle_finger_jitter_rad * u * (is_abduction(info) ? 0.5 : 1.0);
    }
  }
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const double u = fraction(rng);
    draw.idle_open[f] = used[f] ? 0.0 : r.idle_finger_open_max * u;
  }
  return draw;
}

GraspPostures table_postures(const GraspDraw& draw) {
  GraspPostures p{preshape_posture(draw.type), contact_posture(draw.type),
                  closed_posture(draw.type, draw.squeeze)};
  const auto used = grasp_fingers(draw.type);
  const JointVector relaxed = relaxed_posture();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto finger = static_cast<std::size_t>(HandLayout::wuji().joint(j).finger);
    double shift = draw.contact_offset_rad[j];
    if (!used[finger]) {
      // Uninvolved fingers hold one posture through the grasp (tucked in the
      // tables): open them part way toward relaxed, plus the joint spread.
      shift = draw.idle_open[finger] * (relaxed[j] - p.contact_rad[j]) + draw.idle_offset_rad[j];
    }
    p.preshape_rad[j] += shift;
    p.contact_rad[j] += shift;
    p.closed_rad[j] += shift;
  }
  const auto& hand = HandLayout::wuji();
  p.preshape_rad = hand.clamp(p.preshape_rad);
  p.contact_rad = hand.clamp(p.contact_rad);
  p.closed_rad = hand.clamp(p.closed_rad);
  return p;
}

}  // namespace seedumi
