#include "drivers/sim/rig_engine.hpp"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

namespace seedumi {
namespace {

constexpr double kTickS = 0.001;
constexpr double kHoverM = 0.07;  // the wrist comes down onto each grasp from this high
constexpr double kSettledSpeedRad_s = 0.15;

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

WristPose blend(const WristPose& a, const WristPose& b, double s) {
  WristPose p;
  for (std::size_t i = 0; i < 3; ++i)
    p.position_m[i] = a.position_m[i] + (b.position_m[i] - a.position_m[i]) * s;
  p.orientation_wxyz = quat_slerp(a.orientation_wxyz, b.orientation_wxyz, s);
  return p;
}

WristPose raised(WristPose p, double dz_m) {
  p.position_m[2] += dz_m;
  return p;
}

double phase_start(const MotionPlan& plan, MotionPhase phase, double fallback) {
  for (const auto& [t, p] : plan.phases()) {
    if (p == phase) return t;
  }
  return fallback;
}

std::vector<int> body_and_children(const mjModel& m, int root) {
  std::vector<int> out;
  for (int b = 0; b < m.nbody; ++b) {
    for (int a = b; a > 0; a = m.body_parentid[a]) {
      if (a == root) {
        out.push_back(b);
        break;
      }
    }
  }
  return out;
}

// The task engine places the operator's copy of the scene; the robot's copy gets the same start.
void place_start(const mjModel& m, mjData& d, const std::vector<TaskStartPose>& start) {
  for (const TaskStartPose& p : start) {
    const int body = mj_name2id(&m, mjOBJ_BODY, p.body.c_str());
    if (body < 0) continue;  // the task engine already refused a scene without it
    const double c = std::cos(0.5 * p.yaw_rad);
    const double s = std::sin(0.5 * p.yaw_rad);
    const std::array<double, 4> q{c, 0.0, 0.0, s};
    const int mocap = m.body_mocapid[body];
    if (mocap >= 0) {
      for (int k = 0; k < 3; ++k) d.mocap_pos[3 * mocap + k] = p.position_m[std::size_t(k)];
      for (int k = 0; k < 4; ++k) d.mocap_quat[4 * mocap + k] = q[std::size_t(k)];
      continue;
    }
    const int joint = m.body_jntadr[body];
    if (joint < 0 || m.jnt_type[joint] != mjJNT_FREE) continue;
    const int adr = m.jnt_qposadr[joint];
    for (int k = 0; k < 3; ++k) d.qpos[adr + k] = p.position_m[std::size_t(k)];
    for (int k = 0; k < 4; ++k) d.qpos[adr + 3 + k] = q[std::size_t(k)];
    const int dof = m.jnt_dofadr[joint];
    for (int k = 0; k < 6; ++k) d.qvel[dof + k] = 0.0;
  }
  mj_forward(&m, &d);
}

// The task engine's scene props on mocap bodies (a ball's tee under its drawn start) go to the
// robot's copy as they are, all but the hand's own mount.
void copy_props(const mjModel& m, const mjData& from, mjData& to, int hand_mocap) {
  for (int k = 0; k < m.nmocap; ++k) {
    if (k == hand_mocap) continue;
    for (int i = 0; i < 3; ++i) to.mocap_pos[3 * k + i] = from.mocap_pos[3 * k + i];
    for (int i = 0; i < 4; ++i) to.mocap_quat[4 * k + i] = from.mocap_quat[4 * k + i];
  }
}

void copy_scene_state(const mjModel& m, const mjData& d, SceneSnapshot& s) {
  s.qpos.assign(d.qpos, d.qpos + m.nq);
  s.mocap_pos.assign(d.mocap_pos, d.mocap_pos + 3 * m.nmocap);
  s.mocap_quat.assign(d.mocap_quat, d.mocap_quat + 4 * m.nmocap);
}

// Between two live demos the operator rests this long, so the verdict can be read.
constexpr std::uint64_t kTaskRestTicks = 2000;

}  // namespace

std::uint64_t task_episode_seed(std::uint64_t seed, std::uint64_t index) {
  // splitmix64 of (seed, index), as app/pipelines/collect's episode_seed.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return (z ^ (z >> 31)) & 0x7FFFFFFFFFFFull;
}

double LiveDiscrepancy::free_mean(SimObject o) const {
  const auto it = per_object.find(o);
  if (it == per_object.end() || it->second.free_ticks == 0) return 0.0;
  return it->second.free_sum_rad / static_cast<double>(it->second.free_ticks);
}

double LiveDiscrepancy::contact_mean(SimObject o) const {
  const auto it = per_object.find(o);
  if (it == per_object.end() || it->second.contact_ticks == 0) return 0.0;
  return it->second.contact_sum_rad / static_cast<double>(it->second.contact_ticks);
}

std::uint64_t LiveDiscrepancy::free_ticks(SimObject o) const {
  const auto it = per_object.find(o);
  return it == per_object.end() ? 0 : it->second.free_ticks;
}

std::uint64_t LiveDiscrepancy::contact_ticks(SimObject o) const {
  const auto it = per_object.find(o);
  return it == per_object.end() ? 0 : it->second.contact_ticks;
}

namespace {
SimRigConfig with_task_file(SimRigConfig config, const std::optional<TaskSpec>& task) {
  if (task) config.task_file = task->file;
  return config;
}

// Teleoperation sends one command per 1 kHz tick; 8 rad/s is above any
// human grasp closing speed, so the bound clips only what no hand should do.
CommandGuardConfig mirror_guard_config() {
  CommandGuardConfig c;
  c.command_period_ns = kNsPerMs;
  c.max_step_rad_per_tick = CommandGuardConfig::step_for_velocity(8.0, 1000.0);
  return c;
}
}  // namespace

RigEngine::RigEngine(SimRigConfig config, std::optional<TaskSpec> task)
    : config_(with_task_file(std::move(config), task)),
      // A task scene has no calibration objects: the schedule idles in free space.
      schedule_(config_.task_file ? std::vector<RigActivity>{gesture_activity(Gesture::OpenClose)}
                : config_.schedule.empty() ? default_schedule()
                                           : config_.schedule),
      human_(std::make_unique<SimHuman>(
          SimHumanConfig{config_.scene, config_.human_exo_seed, human_dynamics()})),
      robot_(std::make_unique<SimRobot>(
          SimRobotConfig{config_.scene, config_.robot_exo_seed, robot_dynamics()})),
      t265_(config_.seed, config_.t265),
      arm_(config_.arm),
      mirror_guard_(mirror_guard_config()) {
  pose_every_ticks_ =
      static_cast<std::uint64_t>(std::max(1.0, std::round(1000.0 / config_.pose_rate_hz)));
  const SimObject first = schedule_.front().object;
  wrist_true_ =
      raised(human_->hand().grasp_pose(first), first == SimObject::FreeSpace ? 0.0 : kHoverM);
  human_->set_object(first, relaxed_posture());
  robot_->set_object(first, relaxed_posture());
  human_->hand().set_mount_pose(wrist_true_);
  robot_->hand().set_mount_pose(wrist_true_);
  arm_.reset(wrist_true_);
  external_targets_ = relaxed_posture();
  external_arm_target_ = wrist_true_;
  begin_activity(0);
  if (config_.task_file) {
    task_spec_ = task ? std::move(*task) : load_task_spec(*config_.task_file);
    start_task_demo();
  }
}

void RigEngine::start_task_demo() {
  const std::uint64_t index = task_status_.episode;
  task_ = std::make_unique<TaskEngine>(*task_spec_, task_episode_seed(config_.seed, index),
                                       config_.human_exo_seed);
  HandSim& robot = robot_->hand();
  robot.switch_object(SimObject::FreeSpace);
  const int grasped = mj_name2id(&robot.model(), mjOBJ_BODY, task_spec_->grasp_body.c_str());
  robot.set_contact_bodies(body_and_children(robot.model(), grasped));
  if (task_->model().nmocap == robot.model().nmocap)  // the same scene file
    copy_props(robot.model(), task_->data(), robot.mutable_data(), robot.index().mocap);
  place_start(robot.model(), robot.mutable_data(), task_->start_poses());
  robot_detector_ = make_detector(*task_spec_, robot.model());
  task_status_.task = task_spec_->name;
  task_status_.episode = index + 1;
  task_status_.seed = task_->seed();
  task_status_.start = task_->start_poses();
  task_status_.duration_s = task_spec_->duration_s;
  task_status_.elapsed_s = 0.0;
  task_status_.done = false;
}

void RigEngine::finish_task_demo() {
  task_status_.done = true;
  task_status_.verdict =
      config_.drive == RobotDrive::External ? robot_detector_->verdict() : task_->verdict();
  task_status_.verdict_episode = task_status_.episode;
  task_done_tick_ = ticks_;
}

void RigEngine::restart_task() {
  if (!task_spec_) return;
  if (!task_status_.done) finish_task_demo();
  start_task_demo();
}

void RigEngine::begin_task_episode(std::uint64_t index) {
  if (!task_spec_) return;
  task_status_.episode = index;
  start_task_demo();
  wrist_true_ = task_->wrist();
  arm_.reset(wrist_true_);
  external_arm_target_ = wrist_true_;
  servo_pipeline_.clear();
  HandSim& hand = robot_->hand();
  hand.set_mount_pose(wrist_true_);
  hand.place_hand_at_mount();
  place_start(hand.model(), hand.mutable_data(), task_->start_poses());
}

std::optional<TaskVerdict> RigEngine::robot_task_verdict() const {
  if (!robot_detector_) return std::nullopt;
  return robot_detector_->verdict();
}

void RigEngine::begin_activity(std::size_t index) {
  activity_index_ = index;
  const RigActivity& a = schedule_[index];
  const std::uint64_t seed = config_.seed * 1000003ull + activity_count_;
  plan_ = a.kind == RigActivity::Kind::Grasp ? MotionPlan::grasp(a.grasp, seed)
                                             : MotionPlan::gesture(a.gesture, seed);
  human_->hand().switch_object(a.object);
  robot_->hand().switch_object(a.object);
  transit_from_ = human_->hand().positions();
  wrist_from_ = wrist_true_;
  activity_start_tick_ = ticks_;
  ++activity_count_;
}

JointVector RigEngine::human_target(double t_act_s) {
  const double tau = t_act_s - transit_s_;
  const JointVector planned = plan_.target(std::max(tau, 0.0));
  if (tau >= 0.0) return planned;
  const double s = min_jerk(t_act_s / transit_s_);
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j)
    q[j] = transit_from_[j] + (planned[j] - transit_from_[j]) * s;
  return q;
}

void RigEngine::update_wrist(double t_act_s) {
  const RigActivity& a = schedule_[activity_index_];
  const WristPose grasp = human_->hand().grasp_pose(a.object);
  const bool gesture = a.kind == RigActivity::Kind::Gesture;
  const WristPose hover = gesture ? grasp : raised(grasp, kHoverM);
  const double tau = t_act_s - transit_s_;
  if (tau < 0.0) {
    wrist_true_ = blend(wrist_from_, hover, min_jerk(t_act_s / transit_s_));
    return;
  }
  if (gesture) {
    wrist_true_ = grasp;
    wrist_true_.position_m[0] += 0.010 * std::sin(2.0 * 3.14159265358979 * 0.30 * tau);
    wrist_true_.position_m[1] += 0.008 * std::sin(2.0 * 3.14159265358979 * 0.45 * tau);
    return;
  }
  const double t_close = phase_start(plan_, MotionPhase::Close, 0.0);
  const double t_rest = phase_start(plan_, MotionPhase::Rest, plan_.duration_s());
  if (tau < t_close) {
    wrist_true_ = blend(hover, grasp, min_jerk(tau / std::max(t_close, 1e-3)));
  } else if (tau < t_rest) {
    wrist_true_ = grasp;
  } else {
    wrist_true_ =
        blend(grasp, hover, min_jerk((tau - t_rest) / std::max(plan_.duration_s() - t_rest, 1e-3)));
  }
}

JointVector RigEngine::robot_command(const JointVector& human_encoder_rad) {
  if (config_.drive == RobotDrive::MirrorHuman) {
    mirror_pipeline_.push_back(human_encoder_rad);
    const auto latency_ticks = static_cast<std::size_t>(std::round(config_.mirror_latency_ms));
    while (mirror_pipeline_.size() > latency_ticks + 1) mirror_pipeline_.pop_front();
    const JointVector command =
        guarded_mirror_command(robot_->exo().static_inverse(mirror_pipeline_.front()));
    arm_.set_target(wrist_true_);
    return command;
  }
  servo_pipeline_.push_back(external_targets_);
  const auto servo_ticks =
      static_cast<std::size_t>(std::round(std::max(config_.latency.servo_delay_ms, 0.0)));
  while (servo_pipeline_.size() > servo_ticks + 1) servo_pipeline_.pop_front();
  const JointVector command = servo_pipeline_.front();
  arm_.set_target(external_arm_target_);
  return command;
}

JointVector RigEngine::guarded_mirror_command(const JointVector& mapped_rad) {
  const RobotStep& previous = robot_->last();
  JointStateSample measured;
  measured.t = {time_ns(), time_ns()};
  measured.position_rad = ticks_ == 0 ? robot_->hand().positions() : previous.position_rad;
  measured.effort_nm = previous.effort_nm;
  if (!mirror_armed_) {
    mirror_guard_.arm(measured);  // every motion starts from the measured position
    mirror_armed_ = true;
    mirror_last_sent_ = measured.position_rad;
  }
  mirror_guard_.submit(mapped_rad, time_ns());
  const GuardOutput out = mirror_guard_.tick(time_ns(), measured);
  // SendNothing / DisableHand: the servo keeps its last checked set-point.
  if (out.send()) mirror_last_sent_ = out.command_rad;
  return mirror_last_sent_;
}

const RigTickOutput& RigEngine::tick() {
  if (task_) return tick_task();
  double t_act = static_cast<double>(ticks_ + 1 - activity_start_tick_) * kTickS;
  if (t_act - transit_s_ >= plan_.duration_s()) {
    begin_activity((activity_index_ + 1) % schedule_.size());
    t_act = kTickS;
  }
  const double tau = t_act - transit_s_;
  phase_ = tau < 0.0 ? MotionPhase::Rest : plan_.phase(tau);
  update_wrist(t_act);
  human_->hand().set_mount_pose(wrist_true_);
  const HumanSample& h = human_->step(human_target(t_act), phase_);

  // The robot: teleoperation through the ideal mapping, or external commands.
  const JointVector command = robot_command(h.encoder_rad);
  robot_->hand().set_mount_pose(arm_.step(kTickS));
  const RobotStep& r = robot_->step(command);
  ++ticks_;

  out_.device_ns = time_ns();
  out_.human.t = {out_.device_ns, 0};
  out_.human.seq = seq_;
  out_.human.angle_rad = h.encoder_rad;
  out_.robot.t = {out_.device_ns, 0};
  out_.robot.seq = seq_;
  out_.robot.angle_rad = r.encoder_rad;
  ++seq_;
  out_.command.t = {kNoDeviceTime, 0};
  out_.command.position_rad = r.command_rad;
  out_.state.t = {out_.device_ns, 0};
  out_.state.position_rad = r.position_rad;
  out_.state.effort_nm = r.effort_nm;
  out_.state.error_code = 0;
  out_.has_pose = ticks_ % pose_every_ticks_ == 0;
  if (out_.has_pose) {
    const WristPose reading =
        t265_.read(wrist_true_, static_cast<double>(pose_every_ticks_) * kTickS);
    out_.pose.t = {out_.device_ns, 0};
    out_.pose.position_m = reading.position_m;
    out_.pose.orientation_wxyz = reading.orientation_wxyz;
    out_.pose.tracker_confidence = 3;
  }

  const RigActivity& a = schedule_[activity_index_];
  const auto closing =
      closing_joints(a.kind == RigActivity::Kind::Grasp ? a.grasp.type : GraspType::Power);
  // Only quasi-static ticks count, so that free space and contact compare
  // like with like (in motion the servo and mirror lag dominate).
  const JointVector human_velocity = human_->hand().velocities();
  double sum = 0.0;
  double fastest = 0.0;
  int n = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!closing[j]) continue;
    sum += std::abs(r.encoder_rad[j] - h.encoder_rad[j]);
    fastest = std::max(fastest, std::abs(human_velocity[j]));
    ++n;
  }
  if (fastest > kSettledSpeedRad_s) return out_;
  LiveDiscrepancy::Tally& tally = live_.per_object[a.object];
  if (h.contact.any() || r.contact.any()) {
    tally.contact_sum_rad += sum / std::max(n, 1);
    ++tally.contact_ticks;
  } else {
    tally.free_sum_rad += sum / std::max(n, 1);
    ++tally.free_ticks;
  }
  return out_;
}

// The task scene: the scripted operator of TaskEngine on the human side, the robot on the same
// scene mirroring it or following external commands, a detector on each side.
const RigTickOutput& RigEngine::tick_task() {
  if (task_status_.done && ticks_ - task_done_tick_ >= kTaskRestTicks) start_task_demo();
  const TaskTickOutput& h = task_->tick();
  wrist_true_ = task_->wrist();
  if (!task_status_.done) task_status_.elapsed_s = static_cast<double>(task_->ticks()) * kTickS;
  if (task_->done() && !task_status_.done) finish_task_demo();

  const JointVector command = robot_command(h.human.angle_rad);
  robot_->hand().set_mount_pose(arm_.step(kTickS));
  const RobotStep& r = robot_->step(command);
  robot_detector_->update(robot_->hand().model(), robot_->hand().data(), r.contact);
  ++ticks_;

  out_.device_ns = time_ns();
  out_.human = h.human;
  out_.human.t = {out_.device_ns, 0};
  out_.human.seq = seq_;
  out_.robot.t = {out_.device_ns, 0};
  out_.robot.seq = seq_;
  out_.robot.angle_rad = r.encoder_rad;
  ++seq_;
  out_.command.t = {kNoDeviceTime, 0};
  out_.command.position_rad = r.command_rad;
  out_.state.t = {out_.device_ns, 0};
  out_.state.position_rad = r.position_rad;
  out_.state.effort_nm = r.effort_nm;
  out_.state.error_code = 0;
  out_.has_pose = h.has_pose;
  if (h.has_pose) {
    out_.pose = h.pose;
    out_.pose.t = {out_.device_ns, 0};
  }
  out_.phase_label = h.phase_label;
  return out_;
}

void RigEngine::set_hand_targets(const JointVector& position_rad) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (std::isfinite(position_rad[j])) external_targets_[j] = position_rad[j];
  }
  external_targets_ = HandLayout::wuji().clamp(external_targets_);
}

void RigEngine::set_arm_target(const WristPose& pose) {
  external_arm_target_ = pose;
}

void RigEngine::set_robot_servo_mode(HandSim::ServoMode mode) {
  robot_->hand().set_servo_mode(mode);
}

SceneSnapshot RigEngine::snapshot(EncoderSide side) const {
  const HandSim& hand = side == EncoderSide::Human ? human_->hand() : robot_->hand();
  SceneSnapshot s;
  s.device_ns = time_ns();
  s.object = hand.object();
  s.position_rad = hand.positions();
  s.mount = side == EncoderSide::Human ? wrist_true_ : arm_.pose();
  if (task_) {
    if (side == EncoderSide::Human) {
      // The operator's hand lives in the task engine's simulation.
      // Same scene file as the robot's copy, so the same joint addresses.
      const mjData& d = task_->data();
      const SceneIndex& index = robot_->hand().index();
      for (std::size_t j = 0; j < kJointCount; ++j) s.position_rad[j] = d.qpos[index.qpos_adr[j]];
      copy_scene_state(task_->model(), d, s);
    } else {
      copy_scene_state(hand.model(), hand.data(), s);
    }
  }
  return s;
}

std::uint32_t RigEngine::robot_joints_at_effort_limit() const {
  std::uint32_t n = 0;
  for (bool b : robot_->last().effort_limited) n += b ? 1u : 0u;
  return n;
}

int RigEngine::instability_count() const {
  if (task_) return task_->instability_count() + robot_->hand().instability_count();
  return human_->hand().instability_count() + robot_->hand().instability_count();
}

}  // namespace seedumi
