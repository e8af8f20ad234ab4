#pragma once
// One demonstration of a task on the simulated rig, with no threads and no
// clock: the task scene (one MuJoCo simulation with the operator's compliant
// hand, the task's free bodies and props), its start drawn from a seed, and
// the virtual operator working through a scripted sequence (approach, grasp,
// the task's main actions, release) whose timing, squeeze, approach and
// task-specific choices are drawn from the same seed, so some demos fail
// naturally. tick() advances 1 ms and returns the human-side samples; the
// success detector watches every step. Callers (app/pipelines/collect) pace it
// and render the fisheye from model() / data() between ticks.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/samples/samples.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/tasks/task_detectors.hpp"
#include "drivers/sim/tasks/task_grasp.hpp"
#include "drivers/sim/tasks/task_spec.hpp"
#include "drivers/sim/wrist.hpp"

namespace seedumi {

// Where a randomised body starts (world frame; yaw about the vertical).
struct TaskStartPose {
  std::string body;
  std::array<double, 3> position_m{};
  double yaw_rad = 0.0;
};

// The start poses for a seed: uniform within each body's range, in the order
// of spec.randomise, from the seed alone (same seed, same poses).
std::vector<TaskStartPose> draw_start_poses(const TaskSpec& spec, const mjModel& model,
                                            std::uint64_t seed);

struct TaskTickOutput {
  TimeNs device_ns = 0;  // sim time: tick x 1 ms
  EncoderSample human;
  bool has_pose = false;
  PoseSample pose;
  std::optional<std::string> phase_label;  // set on the tick a new scripted action begins
};

class TaskEngine {
 public:
  // Loads the task scene, places the bodies for `seed`, draws the operator's
  // variation from it and builds the script. ConfigError for a bad scene.
  TaskEngine(TaskSpec spec, std::uint64_t seed, std::uint64_t exo_seed = kDefaultHumanExoSeed);
  ~TaskEngine();

  const TaskTickOutput& tick();
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t total_ticks() const { return total_ticks_; }
  bool done() const { return ticks_ >= total_ticks_; }
  TimeNs time_ns() const { return static_cast<TimeNs>(ticks_) * kNsPerMs; }

  const TaskSpec& spec() const { return spec_; }
  std::uint64_t seed() const { return seed_; }
  const std::vector<TaskStartPose>& start_poses() const { return start_; }
  // The operator's draws for this demo (squeeze, timing factors, offsets...), by name.
  const std::map<std::string, double>& operator_draws() const { return draws_; }
  std::string_view detector_name() const { return detector_->name(); }
  TaskVerdict verdict() const { return detector_->verdict(); }
  const WristPose& wrist() const { return wrist_; }
  int instability_count() const { return human_->hand().instability_count(); }

  const mjModel& model() const { return human_->hand().model(); }
  const mjData& data() const { return human_->hand().data(); }

 private:
  struct WristKey {
    double t_s;
    WristPose pose;
  };
  struct FingerKey {
    double t_s;
    JointVector posture;
  };
  struct Action {
    double t_s;
    MotionPhase phase;
    std::string label;
  };
  void place_bodies();
  void build_script();
  void script_spray(const WristPose& grasp, const WristPose& hover);
  void script_ball(const WristPose& grasp, const WristPose& hover);
  void script_wipe(const WristPose& grasp, const WristPose& hover);
  // The grasping tasks' common opening: preshape over the object, approach, descend to the
  // grasp with the hand open. Restarts the script; returns the time the hand reaches the grasp.
  double script_approach(const WristPose& grasp, const WristPose& hover, const JointVector& open);
  double draw_normal(const std::string& name, double mean, double sd, double lo, double hi);
  double jittered(double duration_s);
  const TaskStartPose* start_of(const std::string& body) const;
  WristPose wrist_at(double t_s) const;
  JointVector fingers_at(double t_s) const;

  TaskSpec spec_;
  std::uint64_t seed_;
  std::unique_ptr<SimHuman> human_;
  std::unique_ptr<SuccessDetector> detector_;
  T265Model t265_;
  std::mt19937_64 rng_;
  std::vector<TaskStartPose> start_;
  std::map<std::string, double> draws_;
  TaskGrasp grasp_;
  std::vector<WristKey> wrist_keys_;
  std::vector<FingerKey> finger_keys_;
  std::vector<Action> actions_;
  std::size_t next_action_ = 0;
  MotionPhase phase_ = MotionPhase::Rest;
  WristPose wrist_;
  std::uint64_t ticks_ = 0;
  std::uint64_t total_ticks_ = 0;
  std::uint32_t seq_ = 0;
  TaskTickOutput out_;
};

}  // namespace seedumi
