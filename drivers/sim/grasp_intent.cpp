#include "drivers/sim/grasp_intent.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace seedumi {
namespace {

constexpr double kPi = 3.14159265358979323846;

constexpr std::array<std::string_view, 5> kGraspNames{"power", "tripod_precision", "pinch",
                                                      "spherical", "lateral_palmar"};
constexpr std::array<std::string_view, 4> kGestureNames{"open_close", "finger_wave", "point",
                                                        "spread"};
constexpr std::array<std::string_view, 6> kPhaseNames{"approach", "close", "hold",
                                                      "release",  "rest",  "gesture"};

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

JointVector fist_posture() {
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    static constexpr std::array<double, kJointsPerFinger> finger{1.20, 0.0, 1.50, 1.00};
    static constexpr std::array<double, kJointsPerFinger> thumb{0.60, -0.60, 0.80, 0.60};
    q[j] = (info.finger == Finger::Thumb ? thumb : finger)[info.joint_in_finger];
  }
  return q;
}

JointVector open_posture() {
  JointVector q{};
  q[HandLayout::index(Finger::Thumb, 0)] = -0.2;
  return q;
}

JointVector spread_posture() {
  JointVector q = open_posture();
  q[HandLayout::index(Finger::Thumb, 0)] = -0.5;
  q[HandLayout::index(Finger::Thumb, 1)] = 0.3;
  q[HandLayout::index(Finger::Index, 1)] = 0.35;
  q[HandLayout::index(Finger::Middle, 1)] = 0.10;
  q[HandLayout::index(Finger::Ring, 1)] = -0.15;
  q[HandLayout::index(Finger::Little, 1)] = -0.40;
  return q;
}

}  // namespace

std::string_view grasp_type_name(GraspType type) {
  return kGraspNames.at(static_cast<std::size_t>(type));
}
std::string_view gesture_name(Gesture gesture) {
  return kGestureNames.at(static_cast<std::size_t>(gesture));
}
std::string_view phase_name(MotionPhase phase) {
  return kPhaseNames.at(static_cast<std::size_t>(phase));
}

std::optional<GraspType> grasp_type_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kGraspNames.size(); ++i) {
    if (kGraspNames[i] == name) return static_cast<GraspType>(i);
  }
  return std::nullopt;
}

std::optional<Gesture> gesture_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kGestureNames.size(); ++i) {
    if (kGestureNames[i] == name) return static_cast<Gesture>(i);
  }
  return std::nullopt;
}

void MotionPlan::add_keyframe(std::size_t finger, double t_s, const JointVector& posture) {
  Keyframe k{t_s, {}};
  for (std::size_t i = 0; i < kJointsPerFinger; ++i)
    k.q[i] = posture[finger * kJointsPerFinger + i];
  auto& keys = keys_[finger];
  if (!keys.empty() && t_s <= keys.back().t_s) k.t_s = keys.back().t_s + 1e-6;
  keys.push_back(k);
  duration_s_ = std::max(duration_s_, k.t_s);
}

void MotionPlan::draw_tremor(std::uint64_t seed, double amplitude_rad) {
  std::mt19937_64 rng(seed ^ 0x7E3A0Bull);
  std::uniform_real_distribution<double> f1(8.0, 11.0), f2(4.0, 6.0), phase(0.0, 2.0 * kPi),
      gain(0.7, 1.3);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    const double joint_scale =
        info.joint_in_finger == 1 ? 0.4 : (info.finger == Finger::Thumb ? 0.8 : 1.0);
    tremor_amp_[j] = amplitude_rad * joint_scale * gain(rng);
    tremor_f1_hz_[j] = f1(rng);
    tremor_f2_hz_[j] = f2(rng);
    tremor_p1_[j] = phase(rng);
    tremor_p2_[j] = phase(rng);
  }
}

MotionPlan MotionPlan::grasp(const GraspIntent& intent, std::uint64_t seed) {
  const GraspDraw draw = draw_grasp(intent, seed);
  return grasp(intent, draw, table_postures(draw), seed);
}

MotionPlan MotionPlan::grasp(const GraspIntent& intent, const GraspDraw& draw,
                             const GraspPostures& postures, std::uint64_t seed) {
  MotionPlan plan;
  plan.draw_ = draw;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> stagger(0.0, std::max(intent.finger_stagger_s, 0.0));
  const double jitter = std::clamp(intent.timing_jitter, 0.0, 0.5);
  auto jittered = [&](double d) { return std::max(0.05, d * (1.0 + jitter * unit(rng))); };
  const double approach = jittered(intent.approach_s);
  const double close = jittered(intent.close_s);
  const double hold = jittered(intent.hold_s);
  const double release = jittered(intent.release_s);
  const double rest = jittered(intent.rest_s);
  const JointVector& open = postures.preshape_rad;
  const JointVector& closed = postures.closed_rad;
  const double t_close = approach;
  const double t_hold = t_close + close;
  const double t_release = t_hold + hold;
  const double t_rest = t_release + release;
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const double s = stagger(rng);
    const double finger_close = close * (1.0 + 0.5 * jitter * unit(rng));
    plan.add_keyframe(f, 0.0, open);
    plan.add_keyframe(f, t_close + s, open);
    plan.add_keyframe(f, t_close + s + std::min(finger_close, close + hold * 0.5), closed);
    plan.add_keyframe(f, t_release + s, closed);
    plan.add_keyframe(f, t_release + s + release * 0.9, open);
  }
  plan.duration_s_ = std::max(plan.duration_s_, t_rest + rest);
  plan.phases_ = {{0.0, MotionPhase::Approach},
                  {t_close, MotionPhase::Close},
                  {t_hold, MotionPhase::Hold},
                  {t_release, MotionPhase::Release},
                  {t_rest, MotionPhase::Rest}};
  plan.draw_tremor(seed, intent.tremor_rad);
  return plan;
}

MotionPlan MotionPlan::gesture(const GestureIntent& intent, std::uint64_t seed) {
  MotionPlan plan;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double jitter = std::clamp(intent.timing_jitter, 0.0, 0.5);
  const double d = std::max(0.5, intent.duration_s * (1.0 + jitter * unit(rng)));
  const JointVector relaxed = relaxed_posture();
  auto at = [&](double fraction) {
    return d * std::clamp(fraction + 0.03 * jitter * unit(rng), 0.0, 1.0);
  };
  for (std::size_t f = 0; f < kFingerCount; ++f) plan.add_keyframe(f, 0.0, relaxed);
  switch (intent.gesture) {
    case Gesture::OpenClose:
      for (std::size_t f = 0; f < kFingerCount; ++f) {
        plan.add_keyframe(f, at(0.2), open_posture());
        plan.add_keyframe(f, at(0.5), fist_posture());
        plan.add_keyframe(f, at(0.8), relaxed);
      }
      break;
    case Gesture::FingerWave: {
      const JointVector bent = fist_posture();
      const std::array<std::size_t, kFingerCount> order{1, 2, 3, 4, 0};
      for (std::size_t k = 0; k < kFingerCount; ++k) {
        const std::size_t f = order[k];
        const double centre = 0.15 + 0.16 * static_cast<double>(k);
        plan.add_keyframe(f, at(centre - 0.1), relaxed);
        plan.add_keyframe(f, at(centre), bent);
        plan.add_keyframe(f, at(centre + 0.1), relaxed);
      }
      break;
    }
    case Gesture::Point: {
      JointVector point = fist_posture();
      for (std::size_t i = 0; i < kJointsPerFinger; ++i)
        point[HandLayout::index(Finger::Index, i)] = 0.0;
      for (std::size_t f = 0; f < kFingerCount; ++f) {
        plan.add_keyframe(f, at(0.3), point);
        plan.add_keyframe(f, at(0.7), point);
        plan.add_keyframe(f, at(0.95), relaxed);
      }
      break;
    }
    case Gesture::Spread:
      for (std::size_t f = 0; f < kFingerCount; ++f) {
        plan.add_keyframe(f, at(0.3), spread_posture());
        plan.add_keyframe(f, at(0.6), spread_posture());
        plan.add_keyframe(f, at(0.9), relaxed);
      }
      break;
  }
  plan.duration_s_ = std::max(plan.duration_s_, d);
  plan.phases_ = {{0.0, MotionPhase::Gesture}};
  plan.draw_tremor(seed, intent.tremor_rad);
  return plan;
}

JointVector MotionPlan::start_posture() const {
  return target(0.0, Tremor::Off);
}

JointVector MotionPlan::target(double t_s, Tremor tremor) const {
  JointVector q{};
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const auto& keys = keys_[f];
    if (keys.empty()) continue;
    std::size_t k = 0;
    while (k + 1 < keys.size() && keys[k + 1].t_s <= t_s) ++k;
    const Keyframe& a = keys[k];
    const Keyframe& b = k + 1 < keys.size() ? keys[k + 1] : keys[k];
    const double s = b.t_s > a.t_s ? min_jerk((t_s - a.t_s) / (b.t_s - a.t_s)) : 0.0;
    for (std::size_t i = 0; i < kJointsPerFinger; ++i) {
      q[f * kJointsPerFinger + i] = a.q[i] + (b.q[i] - a.q[i]) * s;
    }
  }
  if (tremor == Tremor::On) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      q[j] +=
          tremor_amp_[j] * (0.75 * std::sin(2.0 * kPi * tremor_f1_hz_[j] * t_s + tremor_p1_[j]) +
                            0.35 * std::sin(2.0 * kPi * tremor_f2_hz_[j] * t_s + tremor_p2_[j]));
    }
  }
  return HandLayout::wuji().clamp(q);
}

MotionPhase MotionPlan::phase(double t_s) const {
  MotionPhase p = phases_.empty() ? MotionPhase::Rest : phases_.front().second;
  for (const auto& [start, phase] : phases_) {
    if (start <= t_s) p = phase;
  }
  return p;
}

}  // namespace seedumi
