#include "app/pipelines/rollout/live_rollout.hpp"

#include <chrono>
#include <optional>
#include <thread>

#include "app/pipelines/rollout/rollout_common.hpp"
#include "core/errors.hpp"
#include "core/policy/live_observation.hpp"
#include "core/safety/guarded_hand.hpp"

namespace seedumi {

void RolloutTap::on_encoders(EncoderSide side, const EncoderSample& sample) {
  if (side == EncoderSide::Robot && collecting_.load()) {
    std::lock_guard lock(mutex_);
    inbox_.encoders.push_back(sample);
  }
  if (downstream_) downstream_->on_encoders(side, sample);
}
void RolloutTap::on_command(const JointCommandSample& sample) {
  if (downstream_) downstream_->on_command(sample);
}
void RolloutTap::on_joint_state(const JointStateSample& sample) {
  if (downstream_) downstream_->on_joint_state(sample);
}
void RolloutTap::on_pose(const PoseSample& sample) {
  if (downstream_) downstream_->on_pose(sample);
}
void RolloutTap::on_frame(const FrameSample& sample) {
  if (collecting_.load() && sample.bgr) {
    std::lock_guard lock(mutex_);
    inbox_.frames.push_back(sample);
  }
  if (downstream_) downstream_->on_frame(sample);
}
void RolloutTap::on_event(const EventSample& sample) {
  if (downstream_) downstream_->on_event(sample);
}

void RolloutTap::set_collecting(bool on) {
  collecting_.store(on);
  if (!on) take();
}

RolloutTap::Inputs RolloutTap::take() {
  std::lock_guard lock(mutex_);
  Inputs out;
  std::swap(out, inbox_);
  return out;
}

namespace {

// How long the rig's streams and the hand's first state may take to appear before a rollout.
constexpr TimeNs kStreamsTimeoutNs = 3 * kNsPerSecond;
// A tick that starts later than this after its deadline is counted late.
constexpr TimeNs kLateTickNs = kNsPerMs;
// Further behind than this, the loop gives up the missed ticks rather than rushing them.
constexpr TimeNs kCatchUpNs = 50 * kNsPerMs;
// The arm's target every this many ticks (100 Hz, the rate rollouts record the arm's pose).
constexpr std::uint64_t kArmTargetTicks = 10;

Pose pose_of(const PoseSample& s) {
  Pose p;
  p.position_m = s.position_m;
  p.orientation_wxyz = s.orientation_wxyz;
  return p;
}

// The newest sample of each stream the observation needs, seen before t0.
struct StreamStart {
  std::optional<EncoderSample> encoders;
  std::optional<FrameSample> frame;
  std::optional<PoseSample> pose;
  bool complete() const { return encoders && frame && pose; }
};

class LiveRun {
 public:
  LiveRun(LiveRolloutRig& rig, Policy& policy, const RolloutOptions& o)
      : rig_(rig), policy_(policy), o_(o), guarded_(rig.hand, rollout_guard_config()) {}
  ~LiveRun() { rig_.tap.set_collecting(false); }
  void prepare();
  void start_episode();
  void run(const LiveRolloutControl& control);
  RolloutEpisode file();

 private:
  bool tick(TimeNs now, std::uint64_t tick, const LiveRolloutControl& control);
  bool end_requested(const LiveRolloutControl& control);
  void ingest();
  void observe(TimeNs t_rel);
  void command(TimeNs now, std::uint64_t tick, const ExecutorCommand& c);
  void log_records();
  void push_frame(const FrameSample& f) {
    live_->push_frame(f.t.host_ns, {f.bgr->data(), f.width, f.height, 0, PixelOrder::Bgr});
  }

  LiveRolloutRig& rig_;
  Policy& policy_;
  const RolloutOptions& o_;
  GuardedHand guarded_;
  std::optional<LiveObservation> live_;
  std::optional<PolicyExecutor> executor_;
  StreamStart start_;
  TimeNs t0_ = 0;
  TimeNs last_pose_ns_ = 0;
  TimeNs ran_ns_ = 0;
  std::int64_t next_k_ = 0;
  std::uint64_t hold_ticks_ = 0;
  std::vector<double> latencies_;
  std::string uid_;
  RolloutEnd end_ = RolloutEnd::Completed;
  RolloutEpisode out_;
};

// Before anything is recorded: every stream the observation needs is flowing and the guard
// arms from the hand's measured position. A rig that cannot is an error, not an episode.
void LiveRun::prepare() {
  if (!rig_.arm) throw ConfigError("live rollout: rig '" + rig_.rig_name + "' has no robot arm");
  rig_.tap.set_collecting(true);
  const TimeNs deadline = monotonic_now_ns() + kStreamsTimeoutNs;
  while (!start_.complete() && monotonic_now_ns() < deadline) {
    RolloutTap::Inputs in = rig_.tap.take();
    if (!in.encoders.empty()) start_.encoders = in.encoders.back();
    if (!in.frames.empty()) start_.frame = in.frames.back();
    if (auto p = rig_.arm->latest_pose()) start_.pose = p;
    if (!start_.complete()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!start_.complete())
    throw Error("live rollout: rig '" + rig_.rig_name + "' delivered no " +
                std::string(!start_.encoders ? "robot-side encoder samples"
                            : !start_.frame  ? "camera frames"
                                             : "arm pose") +
                " within 3 s (is the rig started, with a camera?)");
  ArmResult armed = guarded_.arm();
  while (armed == ArmResult::NoJointState && monotonic_now_ns() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    armed = guarded_.arm();
  }
  if (armed != ArmResult::Armed)
    throw Error("live rollout: the command guard would not arm (" +
                std::string(arm_result_name(armed)) + "): " + guarded_.status().last_fault_reason);
}

void LiveRun::start_episode() {
  const std::optional<TaskSpec> task = rollout_task(o_);
  EpisodeRequest req;
  req.kind = EpisodeKind::Rollout;
  req.task = task ? task->catalog_task : o_.task;
  req.operator_name = o_.operator_name;
  req.notes = "rollout of " + policy_.metadata().policy_id + " on live rig " + rig_.rig_name;
  req.header_extra["rollout_policy"] = policy_json(policy_, o_).dump();
  req.header_extra["rollout_seed"] = std::to_string(o_.seed);
  req.header_extra["rollout_scene"] =
      "live rig " + rig_.rig_name + " (the operator resets the scene; no detector)";
  req.header_extra["rollout_clock"] = "wall clock, monotonic host time";
  policy_.reset();
  uid_ = rig_.recording.start_episode(req);
  out_.uid = uid_;
  t0_ = monotonic_now_ns();
  live_.emplace(o_.sample, t0_);
  executor_.emplace(policy_, PolicyExecutorConfig{o_.chunks, o_.sample.fps});
  // The newest sample of each stream before t0, so tick 0 interpolates between it and the next.
  live_->push_encoders(start_.encoders->t.host_ns, start_.encoders->angle_rad,
                       start_.encoders->error_flags);
  push_frame(*start_.frame);
  live_->push_pose(start_.pose->t.host_ns, pose_of(*start_.pose));
  last_pose_ns_ = start_.pose->t.host_ns;
}

void LiveRun::run(const LiveRolloutControl& control) {
  const auto total = static_cast<std::uint64_t>(std::llround(o_.duration_s * 1000.0));
  for (std::uint64_t i = 0; i < total; ++i) {
    const TimeNs deadline = t0_ + static_cast<TimeNs>(i) * kNsPerMs;
    TimeNs now = monotonic_now_ns();
    if (now < deadline) std::this_thread::sleep_for(std::chrono::nanoseconds(deadline - now));
    now = monotonic_now_ns();
    if (now - deadline > kLateTickNs) ++out_.late_ticks;
    if (now - deadline > kCatchUpNs) i = static_cast<std::uint64_t>((now - t0_) / kNsPerMs);
    ran_ns_ = now - t0_;
    if (!tick(now, i, control)) return;
  }
  ran_ns_ = monotonic_now_ns() - t0_;
}

bool LiveRun::end_requested(const LiveRolloutControl& control) {
  if (control.estop && control.estop->load()) {
    guarded_.estop();
    end_ = RolloutEnd::EStopped;
    out_.reason = "e-stop";
  } else if (control.cancel.cancelled()) {
    end_ = RolloutEnd::Cancelled;
    out_.reason = "cancelled by the operator";
  } else if (control.pause && control.pause->load()) {
    end_ = RolloutEnd::Cancelled;
    out_.reason = "paused by the operator";
  } else if (control.stop && control.stop->load()) {
    end_ = RolloutEnd::OperatorStopped;
    out_.reason = "at " + std::to_string(static_cast<double>(ran_ns_) * 1e-9) + " s";
  } else {
    return false;
  }
  return true;
}

bool LiveRun::tick(TimeNs now, std::uint64_t tick, const LiveRolloutControl& control) {
  if (end_requested(control)) return false;
  ingest();
  observe(now - t0_);
  const ExecutorCommand c = executor_->command_at(now - t0_);
  if (c.state == ExecutorState::Stopped) {
    end_ = RolloutEnd::PolicyStopped;
    out_.reason = c.stop_reason;
    return false;
  }
  command(now, tick, c);
  const GuardOutput g = guarded_.tick(now);
  if (g.action == GuardAction::DisableHand || g.state == GuardState::Faulted ||
      g.state == GuardState::EStopped) {
    end_ = g.state == GuardState::EStopped ? RolloutEnd::EStopped : RolloutEnd::GuardFault;
    out_.reason = guarded_.status().last_fault_reason;
    return false;
  }
  if (g.send()) ++out_.commands_sent;
  log_records();
  return true;
}

void LiveRun::ingest() {
  RolloutTap::Inputs in = rig_.tap.take();
  for (const EncoderSample& e : in.encoders)
    live_->push_encoders(e.t.host_ns, e.angle_rad, e.error_flags);
  for (const FrameSample& f : in.frames) {
    push_frame(f);
    ++out_.frames;
  }
  const std::optional<PoseSample> p = rig_.arm->latest_pose();
  if (p && p->t.host_ns > last_pose_ns_) {
    live_->push_pose(p->t.host_ns, pose_of(*p));
    last_pose_ns_ = p->t.host_ns;
  }
}

void LiveRun::observe(TimeNs t_rel) {
  while (live_->ready(next_k_)) {
    PolicyObservation obs;
    obs.step = next_k_;
    obs.prompt = o_.prompt;
    live_->build(next_k_, obs.sample);
    executor_->observe(std::move(obs), t_rel);
    ++next_k_;
  }
}

void LiveRun::command(TimeNs now, std::uint64_t tick, const ExecutorCommand& c) {
  if (c.state == ExecutorState::Holding) ++hold_ticks_;
  if (c.state != ExecutorState::Running) return;  // the guard repeats the last command: a hold
  const DecodedAction a = decode_action(c.action, live_->first_wrist_pose(), o_.sample);
  guarded_.submit(a.hand_command_rad, now);
  if (tick % kArmTargetTicks != 0) return;
  PoseSample target;
  target.t = {kNoDeviceTime, now};
  target.position_m = a.wrist_pose.position_m;
  target.orientation_wxyz = a.wrist_pose.orientation_wxyz;
  rig_.arm->set_pose_target(target);
}

void LiveRun::log_records() {
  for (const InferenceRecord& r : executor_->take_records()) {
    latencies_.push_back(r.latency_ms);
    ++out_.inferences;
    rig_.recording.mark(inference_record_text(r));
  }
}

RolloutEpisode LiveRun::file() {
  // The hand keeps its last checked command (an e-stop already disabled it). A stop does not
  // wait for a hung server: an inference in flight is interrupted.
  if (end_ != RolloutEnd::Completed && end_ != RolloutEnd::OperatorStopped &&
      executor_->request_in_flight())
    policy_.interrupt();
  log_records();
  rig_.tap.set_collecting(false);
  rig_.recording.mark("rollout " + std::string(rollout_end_name(end_)) +
                      (out_.reason.empty() ? std::string() : ": " + out_.reason));
  out_.end = end_;
  out_.sim_duration_s = static_cast<double>(ran_ns_) * 1e-9;
  out_.policy_steps = next_k_;
  out_.hold_s = static_cast<double>(hold_ticks_) * 1e-3;
  out_.latency_p50_ms = percentile(latencies_, 0.50);
  out_.latency_p99_ms = percentile(latencies_, 0.99);
  const EpisodeSummary summary = rig_.recording.stop_episode();
  out_.folder = summary.folder;
  for (const auto& s : summary.streams) out_.dropped += s.dropped;
  out_.wall_s = static_cast<double>(monotonic_now_ns() - t0_) * 1e-9;
  const PolicyMetadata& m = policy_.metadata();
  const std::string notes = "rollout of " + m.policy_id + " on live rig " + rig_.rig_name +
                            rollout_end_note(m, rollout_end_name(end_), out_.reason) +
                            "; success label by the operator";
  rig_.catalog.set_notes(uid_, notes);
  if (!summary.error.empty())
    throw IoError("episode " + uid_ + ": recorder failed: " + summary.error);
  return out_;
}

}  // namespace

RolloutEpisode run_live_rollout(LiveRolloutRig& rig, Policy& policy, const RolloutOptions& o,
                                const LiveRolloutControl& control) {
  RolloutOptions checked = o;
  checked.episodes = 1;
  checked.validate();
  check_action_width(policy, o.sample);
  LiveRun run(rig, policy, o);
  run.prepare();
  run.start_episode();
  run.run(control);
  return run.file();
}

}  // namespace seedumi
