#pragma once
// A CalibrationBackend double that does nothing until the test calls step(): each step()
// delivers one event (a robot-check result, one progress event of the current stage, or the
// end of a stage), on the GUI thread like the studio's backend. Stages "run" kEventsPerStep
// progress events each and fill the report the pages read.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "widgets/mapping/calibration_backend.hpp"

namespace seedumi::test {

class FakeCalibrationBackend final : public CalibrationBackend {
 public:
  static constexpr std::size_t kEventsPerStep = 3;

  const std::string& rig() const override { return rig_; }
  std::vector<std::string> calibration_objects() const override {
    return {"rigid_block", "rubber_ball"};
  }
  bool reset(CalibrationScale scale, const CalibrationOptions& options) override {
    if (busy()) return false;
    ++resets;
    scale_ = scale;
    options_ = options;
    report_ = {};
    report_.options = options;
    rounds_ = 0;
    return true;
  }
  bool start(std::vector<CalibrationStep> steps, ProgressFn progress,
             FinishedFn finished) override {
    if (busy()) return false;
    pending_.assign(steps.begin(), steps.end());
    progress_ = std::move(progress);
    finished_ = std::move(finished);
    events_ = 0;
    cancelled_ = false;
    return true;
  }
  void cancel() override { cancelled_ = true; }
  bool busy() const override { return !pending_.empty() || robot_check_.has_value(); }
  const CalibrationOptions& options() const override { return options_; }
  const CalibrationReport& report() const override { return report_; }
  std::size_t rounds_done() const override { return rounds_; }
  bool check_robot(RobotCheckFn done) override {
    if (busy()) return false;
    robot_check_ = std::move(done);
    return true;
  }
  AcceptedMapping accept() override {
    ++accepts;
    return {"map-fake", "/nonexistent/map-fake", {MappingValidation::Passed, {}}};
  }

  // Delivers the next event; false when there was nothing to deliver.
  bool step() {
    if (robot_check_) {
      RobotCheckFn done = std::move(*robot_check_);
      robot_check_.reset();
      RobotCheckResult r;
      r.ok = true;
      r.scene = "fake";
      r.arm_result = "armed";
      done(r);
      return true;
    }
    if (pending_.empty()) return false;
    if (cancelled_) {
      pending_.clear();
      finish(StepOutcome::Cancelled);
      return true;
    }
    if (events_ < kEventsPerStep) {
      CalibrationProgress p;
      p.stage = stage_of(pending_.front());
      p.done = ++events_;
      p.total = kEventsPerStep;
      if (progress_) progress_(p);
      return true;
    }
    complete(pending_.front());
    pending_.pop_front();
    events_ = 0;
    if (pending_.empty()) finish(StepOutcome::Done);
    return true;
  }

  int resets = 0;
  int accepts = 0;

 private:
  static CalibrationStage stage_of(CalibrationStep s) {
    switch (s) {
      case CalibrationStep::Babble:
        return CalibrationStage::Babbling;
      case CalibrationStep::FitInitial:
        return CalibrationStage::FitMapping;
      case CalibrationStep::Demonstrate:
        return CalibrationStage::Demonstrations;
      case CalibrationStep::RefineRound:
        return CalibrationStage::FineTune;
      case CalibrationStep::Evaluate:
        return CalibrationStage::Evaluate;
    }
    return CalibrationStage::Babbling;
  }
  void complete(CalibrationStep s) {
    if (s == CalibrationStep::Babble) report_.babbling_samples = 200000;
    if (s == CalibrationStep::RefineRound) ++rounds_;
  }
  void finish(StepOutcome outcome) {
    FinishedFn f = std::move(finished_);
    if (f) f(outcome, {});
  }

  std::string rig_ = "fake-rig";
  CalibrationScale scale_ = CalibrationScale::Quick;
  CalibrationOptions options_;
  CalibrationReport report_;
  std::size_t rounds_ = 0;
  std::deque<CalibrationStep> pending_;
  ProgressFn progress_;
  FinishedFn finished_;
  std::optional<RobotCheckFn> robot_check_;
  std::size_t events_ = 0;
  bool cancelled_ = false;
};

}  // namespace seedumi::test
