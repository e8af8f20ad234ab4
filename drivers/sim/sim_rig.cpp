#include "drivers/sim/sim_rig.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr TimeNs kTickNs = kNsPerMs;
constexpr TimeNs kLateNs = 2 * kNsPerMs;
// Behind by less than this (a busy machine): catch up at full speed, which
// the engine does at >10x real time, so every tick and sample still exists.
// Further behind (a suspended process): skip ahead instead of bursting.
constexpr TimeNs kGiveUpNs = 1000 * kNsPerMs;

void sleep_until_monotonic(TimeNs deadline_ns) {
  timespec ts{static_cast<time_t>(deadline_ns / kNsPerSecond),
              static_cast<long>(deadline_ns % kNsPerSecond)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::string activity_text(const RigActivity& a) {
  if (a.kind == RigActivity::Kind::Gesture)
    return "sim: gesture " + std::string(gesture_name(a.gesture.gesture));
  return "sim: " + std::string(grasp_type_name(a.grasp.type)) + " grasp on " +
         std::string(object_name(a.object));
}

}  // namespace

SimRig::SimRig(SimRigConfig config, SampleSink& sink)
    : config_(std::move(config)), sink_(sink), engine_(std::make_unique<RigEngine>(config_)) {
  human_snapshot_ = engine_->snapshot(EncoderSide::Human);
  robot_snapshot_ = engine_->snapshot(EncoderSide::Robot);
  task_status_ = engine_->task_status();
  SimRigDevices::create(*this);
}

SimRig::~SimRig() {
  stop();
}

EncoderSource& SimRig::human_encoders() {
  return *human_device_;
}
EncoderSource& SimRig::robot_encoders() {
  return *robot_device_;
}
RobotHand& SimRig::hand() {
  return *hand_device_;
}
PoseSource& SimRig::wrist_pose() {
  return *pose_device_;
}
RobotArm& SimRig::arm() {
  return *arm_device_;
}

void SimRig::start() {
  // Every stream on before the thread's first tick, so all of them start on the same tick.
  for (auto& s : streams_) s.store(true);
  ensure_thread();
}

void SimRig::stop() {
  // Join first, then close the streams: the thread stops between ticks, so
  // every stream ends on the same whole tick.
  std::lock_guard lock(lifecycle_mutex_);
  stop_requested_.store(true);
  if (thread_.joinable()) thread_.join();
  running_.store(false);
  for (auto& s : streams_) s.store(false);
}

void SimRig::start_stream(Stream stream) {
  streams_[static_cast<std::size_t>(stream)].store(true);
  ensure_thread();
}

void SimRig::ensure_thread() {
  std::lock_guard lock(lifecycle_mutex_);
  if (running_.load()) return;
  if (thread_.joinable()) thread_.join();  // a thread that ended after its last stream stopped
  stop_requested_.store(false);
  running_.store(true);
  thread_ = std::thread([this] { run(); });
}

void SimRig::stop_stream(Stream stream) {
  streams_[static_cast<std::size_t>(stream)].store(false);
  bool any = false;
  for (const auto& s : streams_) any = any || s.load();
  if (!any) stop();
}

void SimRig::command_hand(const JointVector& position_rad) {
  if (config_.drive != RobotDrive::External) {
    ignored_commands_.fetch_add(1);
    return;
  }
  const auto transport_ns =
      static_cast<TimeNs>(std::llround(config_.latency.hand_transport_delay_ms * 1e6));
  std::lock_guard lock(mailbox_mutex_);
  // A link that stops being drained (the physics thread stopped) keeps only the newest second.
  if (in_flight_.size() >= 4096) in_flight_.pop_front();
  in_flight_.push_back({monotonic_now_ns() + transport_ns, position_rad});
}

void SimRig::command_arm(const PoseSample& target) {
  if (config_.drive != RobotDrive::External) {
    ignored_commands_.fetch_add(1);
    return;
  }
  WristPose pose{target.position_m, target.orientation_wxyz};
  for (double v : pose.position_m) {
    if (!std::isfinite(v)) return;
  }
  std::lock_guard lock(mailbox_mutex_);
  pending_arm_target_ = pose;
}

void SimRig::set_hand_servo_mode(HandSim::ServoMode mode) {
  hand_enabled_.store(mode == HandSim::ServoMode::Active);
  std::lock_guard lock(mailbox_mutex_);
  pending_servo_mode_ = mode;
}

std::optional<JointStateSample> SimRig::latest_joint_state() const {
  std::lock_guard lock(mailbox_mutex_);
  return latest_state_;
}

std::optional<PoseSample> SimRig::latest_arm_pose() const {
  std::lock_guard lock(mailbox_mutex_);
  return latest_arm_pose_;
}

SceneSnapshot SimRig::snapshot(EncoderSide side) const {
  std::lock_guard lock(mailbox_mutex_);
  return side == EncoderSide::Human ? human_snapshot_ : robot_snapshot_;
}

LiveTaskStatus SimRig::task_status() const {
  std::lock_guard lock(mailbox_mutex_);
  return task_status_;
}

void SimRig::restart_task() {
  std::lock_guard lock(mailbox_mutex_);
  pending_task_restart_ = true;
}

SimRigStats SimRig::stats() const {
  std::lock_guard lock(mailbox_mutex_);
  return stats_;
}

DeviceStatus SimRig::status() const {
  std::lock_guard lock(mailbox_mutex_);
  if (!failure_.empty()) return {StatusLevel::Error, "physics stopped: " + failure_};
  if (!running_.load()) return {StatusLevel::Ok, "stopped"};
  char text[160];
  if (stats_.ticks > 1000 && stats_.real_time_factor < 0.95) {
    std::snprintf(text, sizeof text, "falling behind real time (%.2fx, %llu late ticks)",
                  stats_.real_time_factor, static_cast<unsigned long long>(stats_.late_ticks));
    return {StatusLevel::Warning, text};
  }
  if (stats_.instabilities > 0) {
    std::snprintf(text, sizeof text, "running, 1000 Hz; %d physics resets after instability",
                  stats_.instabilities);
    return {StatusLevel::Warning, text};
  }
  std::snprintf(text, sizeof text, "running, 1000 Hz physics, %s",
                std::string(object_name(stats_.object)).c_str());
  return {StatusLevel::Ok, text};
}

void SimRig::publish(const RigTickOutput& out) {
  const TimeNs host = monotonic_now_ns();
  if (stream_on(Stream::HumanEncoders)) {
    EncoderSample s = out.human;
    s.t.host_ns = host;
    sink_.on_encoders(EncoderSide::Human, s);
  }
  if (stream_on(Stream::RobotEncoders)) {
    EncoderSample s = out.robot;
    s.t.host_ns = host;
    sink_.on_encoders(EncoderSide::Robot, s);
  }
  if (stream_on(Stream::Hand)) {
    JointCommandSample c = out.command;
    c.t.host_ns = host;
    sink_.on_command(c);
    JointStateSample st = out.state;
    st.t.host_ns = host;
    sink_.on_joint_state(st);
  }
  if (out.has_pose && stream_on(Stream::Pose)) {
    PoseSample p = out.pose;
    p.t.host_ns = host;
    sink_.on_pose(p);
  }
}

void SimRig::run() {
  const TimeNs wall_start = monotonic_now_ns();
  TimeNs origin = wall_start;
  std::uint64_t paced_ticks = 0;
  std::uint64_t ticks = 0;
  std::uint64_t late = 0;
  std::uint64_t skipped = 0;
  std::uint64_t last_activity = 0;
  try {
    while (!stop_requested_.load()) {
      TimeNs deadline = origin + static_cast<TimeNs>(paced_ticks) * kTickNs;
      TimeNs now = monotonic_now_ns();
      if (now < deadline) {
        sleep_until_monotonic(deadline);
      } else if (now - deadline > kGiveUpNs) {
        const auto behind = static_cast<std::uint64_t>((now - deadline) / kTickNs);
        skipped += behind;
        origin = now - static_cast<TimeNs>(paced_ticks) * kTickNs;
      } else if (now - deadline > kLateNs) {
        ++late;
      }
      {
        std::lock_guard lock(mailbox_mutex_);
        // The newest command that has crossed the link by now (older ones are superseded).
        const TimeNs arrived_ns = monotonic_now_ns();
        while (!in_flight_.empty() && in_flight_.front().due_ns <= arrived_ns) {
          pending_targets_ = in_flight_.front().position_rad;
          in_flight_.pop_front();
        }
        if (pending_targets_) engine_->set_hand_targets(*pending_targets_);
        if (pending_arm_target_) engine_->set_arm_target(*pending_arm_target_);
        if (pending_servo_mode_) engine_->set_robot_servo_mode(*pending_servo_mode_);
        pending_targets_.reset();
        pending_arm_target_.reset();
        pending_servo_mode_.reset();
        if (pending_task_restart_) engine_->restart_task();
        pending_task_restart_ = false;
      }
      const RigTickOutput& out = engine_->tick();
      ++paced_ticks;
      ++ticks;
      publish(out);
      const std::uint64_t index = engine_->activity_count();
      if (index != last_activity) {
        last_activity = index;
        EventSample e;
        e.t = {out.device_ns, monotonic_now_ns()};
        e.kind = EventKind::Mark;
        e.text = activity_text(engine_->current_activity());
        sink_.on_event(e);
      }
      std::lock_guard lock(mailbox_mutex_);
      JointStateSample st = out.state;
      st.t.host_ns = monotonic_now_ns();
      latest_state_ = st;
      PoseSample arm;
      arm.t = {out.device_ns, st.t.host_ns};
      arm.position_m = engine_->arm_pose().position_m;
      arm.orientation_wxyz = engine_->arm_pose().orientation_wxyz;
      latest_arm_pose_ = arm;
      human_snapshot_ = engine_->snapshot(EncoderSide::Human);
      robot_snapshot_ = engine_->snapshot(EncoderSide::Robot);
      task_status_ = engine_->task_status();
      stats_.ticks = ticks;
      stats_.late_ticks = late;
      stats_.skipped_ticks = skipped;
      const double wall_s = static_cast<double>(monotonic_now_ns() - wall_start) * 1e-9;
      stats_.real_time_factor = wall_s > 0 ? static_cast<double>(ticks) * 1e-3 / wall_s : 0.0;
      stats_.instabilities = engine_->instability_count();
      stats_.object = engine_->current_object();
      stats_.phase = engine_->current_phase();
      stats_.robot_joints_at_effort_limit = engine_->robot_joints_at_effort_limit();
      stats_.discrepancy = engine_->live_discrepancy();
    }
  } catch (const std::exception& e) {
    std::lock_guard lock(mailbox_mutex_);
    failure_ = e.what();
  }
  running_.store(false);
}

}  // namespace seedumi
