// The operator's motor programme: contact postures per grasp type, and the
// rules that turn them into pre-shape and closure targets.
#include <algorithm>
#include <cmath>

#include "drivers/sim/grasp_intent.hpp"

namespace seedumi {
namespace {

// Order: thumb (cmc_flex, cmc_abd, mcp, ip), then index, middle, ring,
// little (mcp_flex, mcp_abd, pip, dip). Found by damped least squares on the
// scene's kinematics with the fingertip pads 1 mm off the object surface at
// the grasp pose (scripts/gen_hand_model.py places the objects); fingers the
// grasp does not use are tucked into a fist beside the object (lifted clear
// of the pen for the pinch).
constexpr JointVector kSpherical{-0.060, -0.524, 1.004,  0.824, 0.359, -0.152, 0.958,
                                 0.708,  0.277,  -0.093, 1.027, 0.777, 0.329,  -0.090,
                                 0.927,  0.694,  0.638,  0.024, 0.511, 0.275};
constexpr JointVector kTripod{-0.010, -0.338, 1.105, 0.844, 0.178, 0.101, 1.029,
                              0.818,  0.146,  0.063, 1.166, 0.914, 1.000, 0.000,
                              1.500,  1.000,  1.000, 0.000, 1.500, 1.000};
constexpr JointVector kPinch{0.235, -0.227, 0.716,  0.554, 0.357, 0.027,  1.089,
                             0.800, -0.200, 0.000,  0.300, 0.200, -0.200, 0.000,
                             0.300, 0.200,  -0.200, 0.000, 0.300, 0.200};
constexpr JointVector kPower{-0.383, -0.738, 1.063, 1.141, 0.493, 0.000, 0.933,
                             0.651,  0.447,  0.000, 1.072, 0.755, 0.482, 0.000,
                             0.947,  0.664,  0.550, 0.000, 1.000, 0.700};
constexpr JointVector kLateral{-0.406, -0.502, 1.449, 1.203, 0.010, 0.000, 1.162,
                               0.972,  -0.007, 0.000, 1.290, 1.050, 0.001, 0.000,
                               1.173,  0.985,  0.170, 0.000, 0.716, 0.582};

// The closure the operator means: the joint change that drives each used
// fingertip pad 20 mm on into the object along the surface normal (12 mm for
// the pinch of the thin pen), from the same inverse kinematics. squeeze
// scales it.
constexpr JointVector kSphericalClose{0.348, 0.137, -0.048, -0.162, -0.005, -0.378, 0.222,
                                      0.155, 0.055, -0.118, 0.283,  0.167,  0.027,  0.162,
                                      0.297, 0.200, -0.137, 0.403,  0.320,  0.308};
constexpr JointVector kTripodClose{0.318, 0.208, -0.368, -0.288, 0.135, 0.055, 0.257,
                                   0.127, 0.168, 0.038,  0.235,  0.082, 0.0,   0.0,
                                   0.0,   0.0,   0.0,    0.0,    0.0,   0.0};
constexpr JointVector kPinchClose{0.261, 0.094, -0.311, -0.255, 0.123, 0.014, 0.111,
                                  0.030, 0.0,   0.0,    0.0,    0.0,   0.0,   0.0,
                                  0.0,   0.0,   0.0,    0.0,    0.0,   0.0};
constexpr JointVector kPowerClose{0.247, 0.407, 0.137,  -0.298, -0.047, 0.0,    0.367,
                                  0.258, 0.002, 0.0,    0.332,  0.200,  -0.045, 0.0,
                                  0.365, 0.255, -0.045, 0.0,    0.365,  0.255};
constexpr JointVector kLateralClose{0.322, 0.378, -0.235, -0.320, 0.162, 0.0,   0.295,
                                    0.123, 0.195, 0.0,    0.277,  0.073, 0.160, 0.0,
                                    0.293, 0.118, 0.003,  0.0,    0.392, 0.328};

// Which fingers a grasp closes on the object (the others stay tucked).
constexpr std::array<bool, kFingerCount> kAllFingers{true, true, true, true, true};
constexpr std::array<bool, kFingerCount> kTripodFingers{true, true, true, false, false};
constexpr std::array<bool, kFingerCount> kPinchFingers{true, true, false, false, false};

// Pre-shape: the used fingers extend (mcp_flex, mcp_abd, pip, dip), the
// thumb backs off along its own closing direction by this many closures.
constexpr std::array<double, kJointsPerFinger> kFingerOpen{0.55, 0.0, 0.60, 0.40};
constexpr double kThumbBackOff = 1.2;
constexpr double kClosingThresholdRad = 0.05;

const std::array<bool, kFingerCount>& fingers_used(GraspType type) {
  switch (type) {
    case GraspType::TripodPrecision:
      return kTripodFingers;
    case GraspType::Pinch:
      return kPinchFingers;
    default:
      return kAllFingers;
  }
}

const JointVector& closing_delta(GraspType type) {
  switch (type) {
    case GraspType::Power:
      return kPowerClose;
    case GraspType::TripodPrecision:
      return kTripodClose;
    case GraspType::Pinch:
      return kPinchClose;
    case GraspType::Spherical:
      return kSphericalClose;
    case GraspType::LateralPalmar:
      return kLateralClose;
  }
  return kPowerClose;
}

}  // namespace

JointVector contact_posture(GraspType type) {
  switch (type) {
    case GraspType::Power:
      return kPower;
    case GraspType::TripodPrecision:
      return kTripod;
    case GraspType::Pinch:
      return kPinch;
    case GraspType::Spherical:
      return kSpherical;
    case GraspType::LateralPalmar:
      return kLateral;
  }
  return kPower;
}

JointVector preshape_posture(GraspType type) {
  JointVector q = contact_posture(type);
  const auto& used = fingers_used(type);
  const JointVector& close = closing_delta(type);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    if (!used[static_cast<std::size_t>(info.finger)]) continue;
    q[j] -=
        info.finger == Finger::Thumb ? kThumbBackOff * close[j] : kFingerOpen[info.joint_in_finger];
  }
  return HandLayout::wuji().clamp(q);
}

JointVector closed_posture(GraspType type, double squeeze) {
  JointVector q = contact_posture(type);
  const JointVector& close = closing_delta(type);
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] += std::max(squeeze, 0.0) * close[j];
  return HandLayout::wuji().clamp(q);
}

JointVector closure_delta(GraspType type) {
  return closing_delta(type);
}

std::array<bool, kFingerCount> grasp_fingers(GraspType type) {
  return fingers_used(type);
}

std::array<bool, kJointCount> closing_joints(GraspType type) {
  std::array<bool, kJointCount> out{};
  const JointVector& close = closing_delta(type);
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = std::abs(close[j]) >= kClosingThresholdRad;
  return out;
}

JointVector relaxed_posture() {
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& info = HandLayout::wuji().joint(j);
    static constexpr std::array<double, kJointsPerFinger> finger{0.20, 0.0, 0.30, 0.20};
    static constexpr std::array<double, kJointsPerFinger> thumb{0.10, -0.30, 0.20, 0.10};
    q[j] = (info.finger == Finger::Thumb ? thumb : finger)[info.joint_in_finger];
  }
  return q;
}

}  // namespace seedumi
