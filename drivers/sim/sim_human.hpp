#pragma once
// The human side, offline: a virtual operator with a compliant hand (the
// same kinematics and exo contact geometry as the robot, lower gain k_h
// toward the intended closure, no backlash) wearing the second exoskeleton
// unit. run() performs a whole grasp intent on a fixed object (or a
// free-space gesture) and returns the human-side trace: where the fingers
// stopped and how hard they squeezed, as the human-worn encoders saw it,
// with the ground truth beside it. Deterministic given the seed.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/exo/exo_unit.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/hand_sim.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {

struct HumanSample {
  double t_s = 0.0;
  MotionPhase phase = MotionPhase::Rest;
  JointVector intent_rad{};    // the operator's intended closure (with tremor)
  JointVector position_rad{};  // where the fingers are
  JointVector effort_nm{};     // the operator's muscle torque
  JointVector encoder_rad{};   // the human-worn exoskeleton unit's reading
  ContactState contact;
};

struct HumanTrace {
  SimObject object = SimObject::FreeSpace;
  GraspDraw draw;  // what the seed drew: type, squeeze, approach (replay it with the approach)
  std::vector<HumanSample> samples;  // one per 1 ms physics step
};

struct SimHumanConfig {
  std::filesystem::path scene = default_scene_path();
  std::uint64_t exo_seed = kDefaultHumanExoSeed;
  HandDynamics dynamics = human_dynamics();
};

class SimHuman {
 public:
  explicit SimHuman(SimHumanConfig config = {});

  HumanTrace run(const GraspIntent& intent, SimObject object, std::uint64_t seed);
  HumanTrace run(const GestureIntent& gesture, std::uint64_t seed);  // free space
  HumanTrace run(const MotionPlan& plan, SimObject object);

  // Step-wise use (the live rig): select the object, reset, then one step per ms.
  void set_object(SimObject object, const JointVector& q0_rad);
  const HumanSample& step(const JointVector& intent_rad, MotionPhase phase);

  HandSim& hand() { return hand_; }
  const HandSim& hand() const { return hand_; }
  ExoskeletonUnit& exo() { return exo_; }
  const ExoskeletonUnit& exo() const { return exo_; }

 private:
  HandSim hand_;
  ExoskeletonUnit exo_;
  HumanSample last_;
};

}  // namespace seedumi
