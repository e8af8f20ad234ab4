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
// Fixed: every grasp of an object is the same grasp (one type, pose, squeeze,
// posture); a seed moves only timing, stagger and tremor. Randomised: a seed
// also draws the grasp type from the intent's list, the squeeze depth, a
// perturbed contact posture, the approach (palm pose relative to the object)
// and the uninvolved fingers' posture, within GraspRanges.
enum class GraspVariety : std::uint8_t { Fixed = 0, Randomised };
std::string_view grasp_variety_name(GraspVariety variety);
std::optional<GraspVariety> grasp_variety_from_name(std::string_view name);

// The spreads a Randomised grasp draws from (uniform within each).
struct GraspRanges {
  double contact_jitter_rad = 0.06;      // used fingers' flexion joints (abduction: a third)
  double approach_offset_m = 0.004;      // palm position in the grasp frame, per axis
  double approach_angle_rad = 0.052;     // palm orientation (about 3 degrees), per axis
  double idle_finger_open_max = 0.6;     // uninvolved fingers: 0 tucked .. 1 relaxed
  double idle_finger_jitter_rad = 0.08;  // and a per-joint spread on top
};

// The palm's pose relative to the object's nominal grasp pose: a translation
// in the grasp frame and a small rotation (rotation vector, grasp frame).
// Moving the palm this way is the same as moving the object the other way.
struct GraspApproach {
  std::array<double, 3> offset_m{};
  std::array<double, 3> rotation_rad{};
};

std::string_view grasp_type_name(GraspType type);
std::optional<GraspType> grasp_type_from_name(std::string_view name);
std::string_view gesture_name(Gesture gesture);
std::optional<Gesture> gesture_from_name(std::string_view name);
std::string_view phase_name(MotionPhase phase);

// One grasp type an object can be held with, and the squeeze depths a
// Randomised grasp draws for it (1 = the nominal closure past contact).
struct GraspOption {
  GraspType type = GraspType::Power;
  double squeeze_min = 0.7;
  double squeeze_max = 1.3;
};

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
  GraspVariety variety = GraspVariety::Fixed;
  GraspRanges ranges;
  // Randomised: the types a seed draws from, each with its squeeze range
  // (empty: just `type`, squeeze 0.7-1.3).
  std::vector<GraspOption> grasp_types;
};

// What one seed drew for a grasp (Fixed: the nominal grasp). Deterministic
// in (intent, seed), and drawn from its own stream so that Fixed plans keep
// the timing they always had.
struct GraspDraw {
  GraspType type = GraspType::Power;
  double squeeze = 1.0;
  GraspApproach approach;
  JointVector contact_offset_rad{};              // added to the used fingers' contact posture
  std::array<double, kFingerCount> idle_open{};  // uninvolved fingers, 0 tucked .. 1 relaxed
  JointVector idle_offset_rad{};                 // added to the uninvolved fingers' posture
};
GraspDraw draw_grasp(const GraspIntent& intent, std::uint64_t seed);

// The two postures a grasp moves between: the pre-shape (open hand, at the
// start and after release) and the closure the operator means (past the
// object). The contact posture lies between them.
struct GraspPostures {
  JointVector preshape_rad{};
  JointVector contact_rad{};
  JointVector closed_rad{};
};
// From the offline tables (grasp_postures.cpp), with the draw's perturbations.
GraspPostures table_postures(const GraspDraw& draw);

// The grasp an object is held with in Fixed mode: the first grasp type of its
// object file (paper 5.1 for the calibration objects); free space gets the
// spherical grasp, closing on nothing. These read the default object catalog
// (resources/sim/objects/) on each call; object_intent() takes a spec.
GraspType grasp_type_for(SimObject object);
GraspIntent default_intent(SimObject object);
// The same intent in Randomised mode, drawing from the object's grasp types
// and within its pose range.
GraspIntent randomised_intent(SimObject object);
// The grasp types an object can be held with, its default first.
std::vector<GraspOption> grasp_types_for(SimObject object);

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
// The joint change from the contact posture to the nominal closure (squeeze 1).
JointVector closure_delta(GraspType type);
// The fingers a grasp closes on the object, and the joints that close it
// (flexion joints of those fingers; all four thumb joints).
std::array<bool, kFingerCount> grasp_fingers(GraspType type);
std::array<bool, kJointCount> closing_joints(GraspType type);

// Timed targets: per finger, a list of keyframes joined by minimum-jerk
// segments, plus tremor on top.
class MotionPlan {
 public:
  // Fixed intents use the tables; Randomised ones the tables perturbed by
  // the draw (SimHuman solves the contact posture in its scene instead).
  static MotionPlan grasp(const GraspIntent& intent, std::uint64_t seed);
  static MotionPlan grasp(const GraspIntent& intent, const GraspDraw& draw,
                          const GraspPostures& postures, std::uint64_t seed);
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
  // What the grasp drew (a gesture: the defaults).
  const GraspDraw& draw() const { return draw_; }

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
  GraspDraw draw_;
  std::array<double, kJointCount> tremor_amp_{};
  std::array<double, kJointCount> tremor_f1_hz_{};
  std::array<double, kJointCount> tremor_f2_hz_{};
  std::array<double, kJointCount> tremor_p1_{};
  std::array<double, kJointCount> tremor_p2_{};
};

}  // namespace seedumi
