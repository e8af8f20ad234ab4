#pragma once
// What the virtual operator means to do, and the timed joint targets that
// come of it. A grasp intent is approach (pre-shape the open hand), close
// (minimum-jerk toward a closure past the object), hold, release, rest; each
// grasp type has its own contact posture, found by inverse kinematics on the
// scene's grasp geometry (fingertip pads 1 mm off the object at its grasp
// pose). Free-space gestures need no object. Timing jitter, per-finger
// stagger and physiological tremor (8-11 Hz plus a slower 4-6 Hz component)
// are drawn from a seed, so the same seed gives the same motion.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {

enum class GraspType : std::uint8_t { Power = 0, TripodPrecision, Pinch, Spherical, LateralPalmar };
enum class Gesture : std::uint8_t { OpenClose = 0, FingerWave, Point, Spread };
enum class MotionPhase : std::uint8_t { Approach = 0, Close, Hold, Release, Rest, Gesture };

std::string_view grasp_type_name(GraspType type);
std::optional<GraspType> grasp_type_from_name(std::string_view name);
std::string_view gesture_name(Gesture gesture);
std::optional<Gesture> gesture_from_name(std::string_view name);
std::string_view phase_name(MotionPhase phase);

struct GraspIntent {
  GraspType type = GraspType::Power;
  double squeeze =
      1.0;  // how far past the contact posture the operator means to close (1 = nominal)
  double approach_s = 0.6;
  double close_s = 0.6;
  double hold_s = 1.4;
  double release_s = 0.5;
  double rest_s = 0.4;
  double timing_jitter = 0.15;     // relative spread of each phase duration
  double finger_stagger_s = 0.04;  // spread of each finger's start
  double tremor_rad = 0.003;       // tremor amplitude at the flexion joints
};

// The grasp each calibration object is held with (paper 5.1, catalog seeds);
// free space gets the spherical grasp, closing on nothing.
GraspType grasp_type_for(SimObject object);
GraspIntent default_intent(SimObject object);

struct GestureIntent {
  Gesture gesture = Gesture::OpenClose;
  double duration_s = 3.0;
  double timing_jitter = 0.15;
  double tremor_rad = 0.003;
};

// Joint postures of the motor programme (rad, HandLayout order).
JointVector contact_posture(GraspType type);
JointVector preshape_posture(GraspType type);
JointVector closed_posture(GraspType type, double squeeze);
JointVector relaxed_posture();
// The fingers a grasp closes on the object, and the joints that close it
// (flexion joints of those fingers; all four thumb joints).
std::array<bool, kFingerCount> grasp_fingers(GraspType type);
std::array<bool, kJointCount> closing_joints(GraspType type);

// Timed targets: per finger, a list of keyframes joined by minimum-jerk
// segments, plus tremor on top.
class MotionPlan {
 public:
  static MotionPlan grasp(const GraspIntent& intent, std::uint64_t seed);
  static MotionPlan gesture(const GestureIntent& intent, std::uint64_t seed);

  double duration_s() const { return duration_s_; }
  JointVector start_posture() const;
  // The intended joint angles at t (held at the ends), with tremor unless
  // asked for the clean plan.
  enum class Tremor : std::uint8_t { On = 0, Off };
  JointVector target(double t_s, Tremor tremor = Tremor::On) const;
  MotionPhase phase(double t_s) const;
  // Start times of the phases (grasps; a gesture has one Gesture phase).
  const std::vector<std::pair<double, MotionPhase>>& phases() const { return phases_; }

 private:
  struct Keyframe {
    double t_s;
    std::array<double, kJointsPerFinger> q;
  };
  void add_keyframe(std::size_t finger, double t_s, const JointVector& posture);
  void draw_tremor(std::uint64_t seed, double amplitude_rad);

  std::array<std::vector<Keyframe>, kFingerCount> keys_{};
  std::vector<std::pair<double, MotionPhase>> phases_;
  double duration_s_ = 0.0;
  std::array<double, kJointCount> tremor_amp_{};
  std::array<double, kJointCount> tremor_f1_hz_{};
  std::array<double, kJointCount> tremor_f2_hz_{};
  std::array<double, kJointCount> tremor_p1_{};
  std::array<double, kJointCount> tremor_p2_{};
};

}  // namespace seedumi
