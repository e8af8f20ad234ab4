#include "app/pipelines/teleop/teleop_loop.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace seedumi {

CommandGuardConfig TeleopOptions::teleop_guard_config() {
  CommandGuardConfig c;
  c.command_period_ns = kNsPerMs;
  // 8 rad/s at 1 kHz, as the sim's built-in mirror: above any human closing speed.
  c.max_step_rad_per_tick = CommandGuardConfig::step_for_velocity(8.0, 1000.0);
  c.missed_periods_to_hold = 5;
  return c;
}

void TeleopOptions::validate() const {
  guard.validate();
  response.validate();
  if (human_stream_timeout_ns <= 0)
    throw ConfigError("teleop: human_stream_timeout_ns must be > 0");
}

TeleopLoop::TeleopLoop(TeleopMapper& mapper, HandPort& hand, RobotArm* arm, TeleopOptions options,
                       TeleopClock clock)
    : mapper_(mapper),
      arm_(arm),
      options_(std::move(options)),
      clock_(clock ? std::move(clock) : TeleopClock(monotonic_now_ns)),
      guarded_(hand, options_.guard),
      detector_(options_.response) {
  options_.validate();
  work_.mapping = mapper_.kind();
  work_.mapping_uid = mapper_.uid();
  publish_stats(PublishLatency::Now);
}

void TeleopLoop::on_human(const EncoderSample& sample) {
  {
    std::lock_guard lock(inbox_mutex_);
    // A loop that stopped stepping keeps only the newest second; the watchdog sees the rest.
    if (human_in_.size() >= 1000) human_in_.erase(human_in_.begin());
    human_in_.push_back(sample);
    ++human_received_;
  }
  inbox_cv_.notify_one();
}

void TeleopLoop::on_robot(const EncoderSample& sample) {
  std::lock_guard lock(inbox_mutex_);
  if (robot_in_.size() >= 1000) robot_in_.erase(robot_in_.begin());
  robot_in_.push_back(sample);
  ++robot_received_;
}

void TeleopLoop::on_robot_state(const JointStateSample& sample) {
  std::lock_guard lock(inbox_mutex_);
  if (state_in_.size() >= 1000) state_in_.erase(state_in_.begin());
  state_in_.push_back(sample);
}

void TeleopLoop::on_pose(const PoseSample& sample) {
  std::lock_guard lock(inbox_mutex_);
  pose_in_ = sample;
}

bool TeleopLoop::wait_for_human(TimeNs timeout_ns) {
  std::unique_lock lock(inbox_mutex_);
  return inbox_cv_.wait_for(lock, std::chrono::nanoseconds(timeout_ns),
                            [&] { return !human_in_.empty() || estop_requested_.load(); });
}

ArmResult TeleopLoop::start(TimeNs now_ns) {
  if (state_.load() != TeleopState::Idle) return ArmResult::AlreadyArmed;
  const ArmResult r = guarded_.arm();
  if (r != ArmResult::Armed) return r;
  mapper_.reset();
  {
    std::lock_guard lock(inbox_mutex_);
    human_in_.clear();  // samples from before the start are not commands
  }
  last_human_ns_ = now_ns;
  has_tick_ = false;
  has_mapped_t_ = false;
  fresh_command_ = false;
  state_.store(TeleopState::Running);
  work_.state = TeleopState::Running;
  publish_stats(PublishLatency::Now);
  return r;
}

void TeleopLoop::estop() {
  estop_requested_.store(true);
  guarded_.estop();  // the hand is disabled now, not at the loop's next step
  inbox_cv_.notify_all();
}

void TeleopLoop::request_resume() {
  resume_requested_.store(true);
}

void TeleopLoop::finish(const std::string& reason) {
  const TeleopState s = state_.load();
  if (s == TeleopState::EStopped || s == TeleopState::Finished) return;
  leave_running(TeleopState::Finished, reason);
  publish_stats(PublishLatency::Now);
}

void TeleopLoop::leave_running(TeleopState next, std::string reason) {
  state_.store(next);
  work_.state = next;
  work_.stop_reason = std::move(reason);
}

TeleopState TeleopLoop::step(TimeNs now_ns) {
  if (estop_requested_.load() && state_.load() != TeleopState::EStopped) {
    leave_running(TeleopState::EStopped, "e-stop");
    publish_stats(PublishLatency::Now);
  }
  const TeleopState entry = state_.load();
  if (entry == TeleopState::Idle || entry == TeleopState::EStopped ||
      entry == TeleopState::Finished)
    return entry;

  const std::optional<PoseSample> pose = drain_inbox();
  honour_resume(now_ns);
  map_human_samples(now_ns);
  watch_human_stream(now_ns);
  tick_guard(now_ns);
  if (pose && arm_ && options_.arm == ArmFollow::WristPose &&
      state_.load() == TeleopState::Running) {
    arm_->set_pose_target(*pose);
    ++work_.arm_targets_sent;
  }
  publish_stats(state_.load() == entry ? PublishLatency::WhenDue : PublishLatency::Now);
  return state_.load();
}

// Takes what the driver threads delivered since the last step; robot joint states feed the
// response detector at once.
std::optional<PoseSample> TeleopLoop::drain_inbox() {
  std::optional<PoseSample> pose;
  {
    std::lock_guard lock(inbox_mutex_);
    human_batch_.swap(human_in_);
    robot_batch_.swap(robot_in_);
    state_batch_.swap(state_in_);
    pose.swap(pose_in_);
    work_.human_samples = human_received_;
    work_.robot_samples = robot_received_;
  }
  human_in_.clear();
  robot_in_.clear();
  state_in_.clear();
  for (const JointStateSample& r : state_batch_)
    detector_.on_robot_position(r.position_rad, r.t.host_ns);
  state_batch_.clear();
  robot_batch_.clear();
  return pose;
}

// The operator's resume is honoured only on a live stream, and only from a loss.
void TeleopLoop::honour_resume(TimeNs now_ns) {
  if (!resume_requested_.exchange(false)) return;
  const TimeNs newest = human_batch_.empty()
                            ? last_human_ns_
                            : std::max(last_human_ns_, human_batch_.back().t.host_ns);
  if (state_.load() == TeleopState::HumanStreamLost &&
      now_ns - newest <= options_.human_stream_timeout_ns) {
    mapper_.reset();
    has_mapped_t_ = false;
    state_.store(TeleopState::Running);
    work_.state = TeleopState::Running;
    work_.stop_reason.clear();
    ++work_.resumes;
  } else {
    resume_refusals_.fetch_add(1);
  }
}

// Each new human sample through the mapping into the guard, timing the inference.
void TeleopLoop::map_human_samples(TimeNs now_ns) {
  const bool running = state_.load() == TeleopState::Running;
  for (const EncoderSample& s : human_batch_) {
    last_human_ns_ = std::max(last_human_ns_, s.t.host_ns);
    if (!running) continue;  // a lost stream stays lost: samples are not commands until resume
    const TimeNs t_ns = s.t.device_ns != kNoDeviceTime ? s.t.device_ns : s.t.host_ns;
    if (has_mapped_t_ && t_ns <= last_mapped_t_ns_) {
      ++work_.unmapped_samples;  // out of order or repeated: the history needs strict time
      continue;
    }
    has_mapped_t_ = true;
    last_mapped_t_ns_ = t_ns;
    const TimeNs t0 = clock_();
    std::optional<JointVector> q;
    try {
      q = mapper_.command({static_cast<double>(t_ns) * 1e-9, s.angle_rad});
    } catch (const std::exception&) {
      q.reset();
    }
    const TimeNs inference_ns = clock_() - t0;
    inference_.add(inference_ns);
    if (!q) {
      ++work_.unmapped_samples;
      continue;
    }
    guarded_.submit(*q, now_ns);
    ++work_.mapped_commands;
    origin_ns_ = s.t.host_ns;
    fresh_command_ = true;
    fresh_inference_ns_ = inference_ns;
  }
  human_batch_.clear();
}

// No human sample for longer than the timeout: hold the last command until the operator resumes.
void TeleopLoop::watch_human_stream(TimeNs now_ns) {
  if (state_.load() != TeleopState::Running ||
      now_ns - last_human_ns_ <= options_.human_stream_timeout_ns)
    return;
  ++work_.stream_losses;
  leave_running(TeleopState::HumanStreamLost,
                "no human sample for " + std::to_string((now_ns - last_human_ns_) / kNsPerMs) +
                    " ms: holding the last command until the operator resumes");
}

// One guard tick per step (tick times must strictly increase); a sent command is timed from the
// human sample that caused it.
void TeleopLoop::tick_guard(TimeNs now_ns) {
  if (has_tick_ && now_ns <= last_tick_ns_) return;
  has_tick_ = true;
  last_tick_ns_ = now_ns;
  const GuardOutput out = guarded_.tick(now_ns);
  if (out.send()) {
    const TimeNs issued_ns = clock_();
    ++work_.commands_sent;
    if (fresh_command_) {
      const TimeNs latency_ns = issued_ns - origin_ns_;
      sample_to_command_.add(latency_ns);
      studio_added_.add(std::max<TimeNs>(latency_ns - fresh_inference_ns_, 0));
      fresh_command_ = false;
    }
    detector_.on_command(out.command_rad, issued_ns, origin_ns_);
  }
  if ((out.state == GuardState::Faulted || out.state == GuardState::EStopped) &&
      state_.load() != TeleopState::GuardStopped) {
    if (estop_requested_.load())
      leave_running(TeleopState::EStopped, "e-stop");
    else
      leave_running(TeleopState::GuardStopped,
                    "the command guard stopped: " + format_guard_status(guarded_.status()));
  }
}

void TeleopLoop::publish_stats(PublishLatency latency) {
  if (latency == PublishLatency::WhenDue && has_summary_ &&
      clock_() - last_summary_ns_ < kSummaryEveryNs) {
    work_.guard = guarded_.status();
    std::lock_guard lock(stats_mutex_);
    const TeleopStats keep = published_;
    published_ = work_;
    published_.sample_to_command = keep.sample_to_command;
    published_.inference = keep.inference;
    published_.studio_added = keep.studio_added;
    published_.command_to_response = keep.command_to_response;
    published_.sample_to_response = keep.sample_to_response;
    return;
  }
  has_summary_ = true;
  last_summary_ns_ = clock_();
  work_.sample_to_command = sample_to_command_.summary();
  work_.inference = inference_.summary();
  work_.studio_added = studio_added_.summary();
  work_.command_to_response = detector_.command_to_response().summary();
  work_.sample_to_response = detector_.sample_to_response().summary();
  work_.response_onsets = detector_.onsets();
  work_.response_timeouts = detector_.timeouts();
  work_.guard = guarded_.status();
  std::lock_guard lock(stats_mutex_);
  published_ = work_;
}

TeleopStats TeleopLoop::stats() const {
  std::lock_guard lock(stats_mutex_);
  return published_;
}

}  // namespace seedumi
