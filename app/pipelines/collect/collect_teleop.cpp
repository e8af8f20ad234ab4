// The teleop method of `seedumi collect`: the virtual operator performs the task on the human
// side of a RigEngine (RobotDrive::External), its exoskeleton samples go through the same
// TeleopLoop and learned mapping as `seedumi teleop` and the studio, and the commands cross the
// sim's transport delay (here, on the sim clock) and servo delay (RigEngine) into the robot hand
// in its own copy of the task scene; the wrist pose drives the arm. The robot's side is recorded
// and judged. Everything runs on the sim clock, one tick at a time.
#include <chrono>
#include <cmath>
#include <deque>

#include "app/pipelines/collect/lockstep_demo.hpp"
#include "app/pipelines/teleop/teleop_loop.hpp"
#include "core/errors.hpp"
#include "drivers/sim/rig_engine.hpp"

namespace seedumi {
namespace {

// The robot hand of the RigEngine behind the HandPort the loop commands: set_targets crosses
// the transport delay on the sim clock, the newest command due is applied before each tick
// (SimRig::command_hand's rule, without the thread).
class LockstepHand final : public HandPort {
 public:
  LockstepHand(RigEngine& rig, TimeNs transport_ns) : rig_(rig), transport_ns_(transport_ns) {}
  void enable() override { rig_.set_robot_servo_mode(HandSim::ServoMode::Active); }
  void disable() override { rig_.set_robot_servo_mode(HandSim::ServoMode::Limp); }
  void set_targets(const JointVector& position_rad) override {
    in_flight_.push_back({now_ns_ + transport_ns_, position_rad});
  }
  std::optional<JointStateSample> latest_state() const override { return latest_; }
  std::uint32_t fault_bits() const override { return 0; }

  void set_now(TimeNs now_ns) { now_ns_ = now_ns; }
  void set_state(const JointStateSample& state) { latest_ = state; }
  // Before a tick at host time now_ns: the newest command that has crossed the link.
  void deliver(TimeNs now_ns) {
    std::optional<JointVector> due;
    while (!in_flight_.empty() && in_flight_.front().due_ns <= now_ns) {
      due = in_flight_.front().position_rad;
      in_flight_.pop_front();
    }
    if (due) rig_.set_hand_targets(*due);
  }

 private:
  struct InFlight {
    TimeNs due_ns;
    JointVector position_rad;
  };
  RigEngine& rig_;
  TimeNs transport_ns_;
  TimeNs now_ns_ = 0;
  std::deque<InFlight> in_flight_;
  std::optional<JointStateSample> latest_;
};

// The RigEngine's arm behind the RobotArm the loop sends the wrist pose to.
class LockstepArm final : public RobotArm {
 public:
  explicit LockstepArm(RigEngine& rig) : rig_(rig) {}
  std::string name() const override { return "sim arm (lockstep)"; }
  void start() override {}
  void stop() override {}
  DeviceStatus status() const override { return {StatusLevel::Ok, "lockstep"}; }
  void set_pose_target(const PoseSample& target) override {
    for (double v : target.position_m) {
      if (!std::isfinite(v)) return;
    }
    rig_.set_arm_target(WristPose{target.position_m, target.orientation_wxyz});
  }
  std::optional<PoseSample> latest_pose() const override {
    PoseSample p;
    p.t = {rig_.time_ns(), kNoDeviceTime};
    p.position_m = rig_.arm_pose().position_m;
    p.orientation_wxyz = rig_.arm_pose().orientation_wxyz;
    return p;
  }

 private:
  RigEngine& rig_;
};

SimRigConfig teleop_rig_config(const CollectOptions& o) {
  SimRigConfig c = load_sim_rig_config(o.task.file);
  c.seed = o.seed;
  c.drive = RobotDrive::External;
  c.latency = teleop_latency(o);
  return c;
}

class TeleopDemo final : public LockstepDemo {
 public:
  TeleopDemo(const CollectOptions& o, int index, LatencyRecorder& run_step_wall)
      : rig_(teleop_rig_config(o), o.task),
        hand_(rig_, static_cast<TimeNs>(
                        std::llround(rig_.config().latency.hand_transport_delay_ms * 1e6))),
        arm_(rig_),
        run_step_wall_(run_step_wall) {
    rig_.begin_task_episode(static_cast<std::uint64_t>(index));
    task_ = rig_.task_engine();
    if (!task_) throw ConfigError(o.task.file.string() + ": not a task scene");
    loop_.emplace(*o.teleop.mapper, hand_, &arm_, TeleopOptions{}, [this] { return now_host_ns_; });
  }

  std::uint64_t seed() const override { return task_->seed(); }
  const std::vector<TaskStartPose>& start_poses() const override { return task_->start_poses(); }
  const std::map<std::string, double>& operator_draws() const override {
    return task_->operator_draws();
  }
  std::string detector_name() const override { return std::string(task_->detector_name()); }
  void add_header_fields(EpisodeHeader& h) const override {
    const SimLatencyParams& l = rig_.config().latency;
    h.extra["teleop_mapping"] = loop_->stats().mapping_uid;
    h.extra["teleop_latency"] = "hand transport " + std::to_string(l.hand_transport_delay_ms) +
                                " ms, servo " + std::to_string(l.servo_delay_ms) + " ms";
    h.extra["teleop_recorded_side"] = "robot (its scene, camera, encoders, arm pose, detector)";
  }
  const mjModel& scene_model() const override { return rig_.robot().hand().model(); }
  const mjData& scene_data() const override { return rig_.robot().hand().data(); }
  std::uint64_t ticks() const override { return task_->ticks(); }
  std::uint64_t total_ticks() const override { return task_->total_ticks(); }

  void begin(Recorder&, const SimClock& clock) override {
    now_host_ns_ = clock.at(0).host_ns;
    hand_.set_now(now_host_ns_);
    JointStateSample state;
    state.t = clock.at(0);
    state.position_rad = rig_.robot().hand().positions();
    hand_.set_state(state);
    const ArmResult armed = loop_->start(now_host_ns_);
    if (armed != ArmResult::Armed)
      throw ConfigError("collect: the teleop loop could not arm the sim hand: " +
                        std::string(arm_result_name(armed)));
  }

  std::optional<std::string> tick(Recorder& rec, const SimClock& clock) override {
    hand_.deliver(clock.at(rig_.time_ns()).host_ns);
    const RigTickOutput& out = rig_.tick();
    now_host_ns_ = clock.at(out.device_ns).host_ns;
    hand_.set_now(now_host_ns_);
    feed_loop(out, clock);
    record(rec, out, clock);
    const auto t0 = std::chrono::steady_clock::now();
    loop_->step(now_host_ns_);
    const TimeNs wall_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count();
    step_wall_.add(wall_ns);
    run_step_wall_.add(wall_ns);
    return out.phase_label;
  }

  TaskVerdict verdict() const override {
    const LiveTaskStatus& s = rig_.task_status();
    if (s.done && s.verdict) return *s.verdict;
    return rig_.robot_task_verdict().value_or(task_->verdict());
  }
  void finish(CollectedEpisode& out) override {
    loop_->finish("episode ended");
    out.teleop = loop_->stats();
    out.step_wall = step_wall_.summary();
  }
  StreamKind encoder_stream() const override { return StreamKind::RobotEncoders; }

 private:
  // What the live tap gives the loop: the operator's encoders and wrist pose, the robot's
  // encoders and joint state (the response the latency measurement looks for).
  void feed_loop(const RigTickOutput& out, const SimClock& clock) {
    const Timestamp t = clock.at(out.device_ns);
    EncoderSample human = out.human;
    human.t = t;
    loop_->on_human(human);
    EncoderSample robot = out.robot;
    robot.t = t;
    loop_->on_robot(robot);
    JointStateSample state = out.state;
    state.t = t;
    loop_->on_robot_state(state);
    hand_.set_state(state);
    if (out.has_pose) {
      PoseSample pose = out.pose;
      pose.t = t;
      loop_->on_pose(pose);
    }
  }

  // The robot side, and the operator's encoders (the loop's input) for reference.
  void record(Recorder& rec, const RigTickOutput& out, const SimClock& clock) {
    const Timestamp t = clock.at(out.device_ns);
    if (task_->ticks() % 512 == 0) {
      for (StreamKind k : {StreamKind::HumanEncoders, StreamKind::RobotEncoders,
                           StreamKind::RobotCommands, StreamKind::RobotJointState})
        wait_for_queue_room(rec, k);
    }
    EncoderSample human = out.human;
    human.t = t;
    rec.on_encoders(EncoderSide::Human, human);
    EncoderSample robot = out.robot;
    robot.t = t;
    rec.on_encoders(EncoderSide::Robot, robot);
    JointCommandSample command = out.command;
    command.t = t;
    rec.on_command(command);
    JointStateSample state = out.state;
    state.t = t;
    rec.on_joint_state(state);
    if (out.has_pose) {
      if (task_->ticks() % 1000 == 0) wait_for_queue_room(rec, StreamKind::WristPose);
      PoseSample arm;
      arm.t = t;
      arm.position_m = rig_.arm_pose().position_m;
      arm.orientation_wxyz = rig_.arm_pose().orientation_wxyz;
      rec.on_pose(arm);
    }
  }

  RigEngine rig_;
  LockstepHand hand_;
  LockstepArm arm_;
  const TaskEngine* task_ = nullptr;
  std::optional<TeleopLoop> loop_;
  TimeNs now_host_ns_ = 0;
  LatencyRecorder step_wall_;
  LatencyRecorder& run_step_wall_;
};

}  // namespace

SimLatencyParams teleop_latency(const CollectOptions& o) {
  if (o.teleop.latency) return *o.teleop.latency;
  return load_sim_rig_config(o.task.file).latency;
}

std::unique_ptr<LockstepDemo> make_teleop_demo(const CollectOptions& options, int index,
                                               LatencyRecorder& run_step_wall) {
  return std::make_unique<TeleopDemo>(options, index, run_step_wall);
}

}  // namespace seedumi
