#pragma once
// Success detectors: one per task kind, computed from the simulation state
// alone (no images, no operator), so demonstrations and later rollouts are
// labelled the same way. update() is called after every physics step;
// verdict() may be asked at any time and is final at the end of the episode.
//   spray_press:   the actuator pressed past press_depth_m for hold_s while the
//                  can is grasped: lifted lift_clear_m clear of the table by the
//                  hand (thumb and two fingers on it) and upright (tilt <= max_tilt_rad).
//   ball_in_basket: at the end, the ball's centre inside the basket's inner
//                  volume and the ball at rest (speed <= rest_speed_m_s).
//   wipe_coverage: the fraction of a cell_m grid over the region that the pad
//                  touched (pad-table contact with at least min_force_n normal
//                  force, the pad's bottom face over the cell centre) reaches
//                  coverage_min.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/sim/hand_sim.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi {

enum class TaskOutcome : std::uint8_t { Failure = 0, Success };
std::string_view task_outcome_name(TaskOutcome outcome);

struct TaskVerdict {
  TaskOutcome outcome = TaskOutcome::Failure;
  std::string detector;     // the detector's name
  std::string metric_name;  // what `metric` measures
  double metric = 0.0;      // the quantity the verdict rests on
  double threshold = 0.0;
  std::string reason;  // one line, for events and notes
};

class SuccessDetector {
 public:
  virtual ~SuccessDetector() = default;
  virtual std::string_view name() const = 0;
  // After each physics step; `hand` is the hand's contact state with the task bodies.
  virtual void update(const mjModel& model, const mjData& data, const ContactState& hand) = 0;
  virtual TaskVerdict verdict() const = 0;
};

// Throws ConfigError when the scene lacks a body or joint the detector needs.
std::unique_ptr<SuccessDetector> make_detector(const TaskSpec& spec, const mjModel& model);

}  // namespace seedumi
