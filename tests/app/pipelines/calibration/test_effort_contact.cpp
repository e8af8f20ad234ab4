// calibrate evaluate tells contact from free space by the recorded robot effort, because the
// recorded episodes carry no contact ground truth. This checks that rule against the sim's
// ground truth (either hand touching the object, as the sim knows it) on one
// grasp per calibration object and a free-space gesture, and prints the agreement per
// threshold (the figures docs/LEARNING.md quotes).
#include <gtest/gtest.h>

#include <cstdio>

#include "app/pipelines/calibration/catalog_stages.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_robot.hpp"

using namespace seedumi;

namespace {

struct Tick {
  JointVector effort_nm;
  bool truth = false;
};

// The robot follows the human encoders (the free-space ideal mapping is close to identity).
void run(SimRobot& robot, SimObject object, const std::vector<JointVector>& human,
         const std::vector<std::uint8_t>& human_contact, std::vector<Tick>& out) {
  robot.set_object(object, human.front());
  for (std::size_t i = 0; i < human.size(); ++i) {
    const RobotStep& s = robot.step(human[i]);
    out.push_back({s.effort_nm, human_contact[i] != 0U || s.contact.any()});
  }
}

}  // namespace

TEST(EffortContact, AgreesWithSimGroundTruth) {
  SimHuman human;
  SimRobot robot;
  std::vector<Tick> ticks;
  for (const SimObject object : kCalibrationObjects) {
    const HumanTrace trace = human.run(default_intent(object), object, 7);
    std::vector<JointVector> e;
    std::vector<std::uint8_t> c;
    for (const auto& s : trace.samples) {
      e.push_back(s.encoder_rad);
      c.push_back(s.contact.any() ? 1U : 0U);
    }
    run(robot, object, e, c, ticks);
  }
  GestureIntent open_close;
  open_close.gesture = Gesture::OpenClose;
  const HumanTrace g = human.run(open_close, 7);
  std::vector<JointVector> e;
  std::vector<std::uint8_t> c;
  for (const auto& s : g.samples) {
    e.push_back(s.encoder_rad);
    c.push_back(s.contact.any() ? 1U : 0U);
  }
  run(robot, SimObject::FreeSpace, e, c, ticks);

  double agreement_at_default = 0.0;
  for (const double fraction : {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}) {
    std::size_t tp = 0, fp = 0, fn = 0, tn = 0;
    for (const Tick& t : ticks) {
      const bool flagged = effort_says_contact(t.effort_nm, fraction);
      (t.truth ? (flagged ? tp : fn) : (flagged ? fp : tn))++;
    }
    const double agreement = static_cast<double>(tp + tn) / static_cast<double>(ticks.size());
    std::printf(
        "fraction %.1f: contact recall %.3f, free flagged %.3f, agreement %.3f (%zu ticks)\n",
        fraction, static_cast<double>(tp) / static_cast<double>(tp + fn),
        static_cast<double>(fp) / static_cast<double>(fp + tn), agreement, ticks.size());
    if (fraction == kContactEffortFraction) agreement_at_default = agreement;
  }
  EXPECT_GT(agreement_at_default, 0.8);
}
