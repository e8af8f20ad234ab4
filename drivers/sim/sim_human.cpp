#include "drivers/sim/sim_human.hpp"

#include <cmath>

#include "drivers/sim/grasp_solver.hpp"

namespace seedumi {

SimHuman::SimHuman(SimHumanConfig config)
    : hand_(config.scene, config.dynamics), exo_(config.exo_seed) {
  set_object(SimObject::FreeSpace, relaxed_posture());
}

void SimHuman::set_object(SimObject object, const JointVector& q0_rad) {
  hand_.set_object(object);
  hand_.reset(q0_rad);
  exo_.reset();
  last_ = HumanSample{};
  last_.position_rad = hand_.positions();
  last_.intent_rad = last_.position_rad;
  last_.encoder_rad = exo_.static_reading(last_.position_rad);
}

const HumanSample& SimHuman::step(const JointVector& intent_rad, MotionPhase phase) {
  hand_.step(intent_rad);
  last_.t_s = hand_.time_s();
  last_.phase = phase;
  last_.intent_rad = intent_rad;
  last_.position_rad = hand_.positions();
  last_.effort_nm = hand_.efforts();
  last_.contact = hand_.contacts();
  last_.encoder_rad =
      exo_.read(last_.position_rad, last_.contact.external_torque_nm, hand_.timestep_s());
  return last_;
}

HumanTrace SimHuman::run(const MotionPlan& plan, SimObject object) {
  HumanTrace trace;
  trace.object = object;
  trace.draw = plan.draw();
  set_object(object, plan.start_posture());
  hand_.set_approach(plan.draw().approach);
  const double dt = hand_.timestep_s();
  const auto steps = static_cast<std::size_t>(std::ceil(plan.duration_s() / dt));
  trace.samples.reserve(steps);
  for (std::size_t i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i + 1) * dt;
    trace.samples.push_back(step(plan.target(t), plan.phase(t)));
  }
  return trace;
}

HumanTrace SimHuman::run(const GraspIntent& intent, SimObject object, std::uint64_t seed) {
  if (intent.variety == GraspVariety::Fixed || object == SimObject::FreeSpace)
    return run(MotionPlan::grasp(intent, seed), object);
  // Randomised: the fingers close on the object where this grasp's approach
  // puts it, so the contact posture is solved in the scene, not looked up.
  const GraspDraw draw = draw_grasp(intent, seed);
  hand_.set_object(object);
  hand_.set_approach(draw.approach);
  const GraspPostures postures = solved_postures(hand_, draw);
  return run(MotionPlan::grasp(intent, draw, postures, seed), object);
}

HumanTrace SimHuman::run(const GestureIntent& gesture, std::uint64_t seed) {
  return run(MotionPlan::gesture(gesture, seed), SimObject::FreeSpace);
}

}  // namespace seedumi
