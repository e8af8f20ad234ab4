#include "app/pipelines/rollout/sim_rollout.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "app/pipelines/rollout/rollout_common.hpp"
#include "app/pipelines/rollout/rollout_scene.hpp"
#include "app/pipelines/rollout/task_record.hpp"
#include "core/errors.hpp"
#include "core/policy/live_observation.hpp"
#include "core/policy/policy_executor.hpp"
#include "core/recorder/episode_lifecycle.hpp"
#include "core/recorder/lockstep_recording.hpp"
#include "core/recorder/recorder.hpp"
#include "core/safety/command_guard.hpp"
#include "drivers/sim_camera/fisheye_renderer.hpp"

namespace seedumi {
namespace {

using SteadyClock = std::chrono::steady_clock;

// How often (sim ticks) a task rollout asks the detector whether it has already succeeded.
constexpr std::uint64_t kVerdictCheckTicks = 100;

// What every episode of one run shares.
struct RunSetup {
  EpisodeStore& store;
  Catalog& catalog;
  Policy& policy;
  const RolloutOptions& o;
  std::optional<TaskSpec> task;
  SessionRecord session;
  std::mt19937 rng;
  nlohmann::json pjson;
  // Every episode of a run shares the scene, so one renderer (one GL context) serves them all.
  std::unique_ptr<FisheyeRenderer> renderer;
  std::string render_mode;
  TimeNs frame_period_ns = 0;
  std::uint64_t total_ticks = 0;
};

// One rollout: set up (scene, episode files, guard, executor), run tick by tick, filed.
class EpisodeRun {
 public:
  EpisodeRun(RunSetup& run, int index);
  void run(const CancelToken& cancel, const std::atomic<bool>* estop);
  RolloutEpisode file();

 private:
  EpisodeRecord make_record();
  EpisodeHeader make_header() const;
  void event(EventKind kind, TimeNs sim_ns, const std::string& text) {
    record_sim_event(*started_.recorder, clock_, kind, sim_ns, text);
  }
  void log_records(TimeNs sim_ns);
  // False when the rollout ended at this tick (end_ and out_.reason say why).
  bool tick(std::uint64_t tick, const CancelToken& cancel, const std::atomic<bool>* estop);
  void record_step(std::uint64_t tick, const RobotStep& s);
  void render_and_observe(TimeNs ts);
  void judge(TimeNs t_end);

  RunSetup& run_;
  std::unique_ptr<RolloutScene> scene_;
  const SteadyClock::time_point wall0_ = SteadyClock::now();
  EpisodeRecord record_;
  StartedEpisode started_;
  SimClock clock_{0};
  RolloutEpisode out_;
  CommandGuard guard_{rollout_guard_config()};
  LiveObservation live_;
  PolicyExecutor executor_;
  std::vector<double> latencies_;
  JointStateSample measured_;
  ArmResult armed_ = ArmResult::Armed;
  JointVector command_{};
  std::optional<Pose> first_wrist_;  // the arm's pose at policy start (RelativeToFirst)
  cv::Mat bgr_;
  std::uint64_t frame_index_ = 0;
  TimeNs next_frame_ns_ = 0;
  std::int64_t next_k_ = 0;
  std::uint64_t hold_ticks_ = 0;
  std::uint64_t ticks_done_ = 0;
  RolloutEnd end_ = RolloutEnd::Completed;
};

EpisodeRun::EpisodeRun(RunSetup& run, int index)
    : run_(run),
      scene_(run.task
                 ? make_task_rollout_scene(*run.task, run.o.seed, static_cast<std::uint64_t>(index))
                 : make_default_rollout_scene()),
      live_(run.o.sample, 0),
      executor_(run.policy, {run.o.chunks, run.o.sample.fps}) {
  if (!run_.renderer) {
    run_.renderer = std::make_unique<FisheyeRenderer>(scene_->model(), FisheyeRendererConfig{});
    run_.render_mode = run_.renderer->mode() == RenderMode::OpenGl
                           ? "opengl (" + run_.renderer->backend_description() + ")"
                           : "degraded (" + run_.renderer->backend_description() + ")";
  }
  run_.policy.reset();
  record_ = make_record();
  RecorderOptions ropts;
  ropts.video = VideoMode::Record;
  ropts.video_config.width = run_.renderer->intrinsics().width;
  ropts.video_config.height = run_.renderer->intrinsics().height;
  ropts.video_config.nominal_fps = run_.o.sample.fps;
  const EpisodeHeader header = make_header();
  started_ =
      start_episode_files(run_.store, run_.catalog, record_, [&](const std::filesystem::path& dir) {
        return std::make_shared<Recorder>(dir, header, ropts);
      });
  clock_ = SimClock{monotonic_now_ns()};
  event(EventKind::Start, 0, record_.uid);
  out_.uid = record_.uid;
  if (run_.task) {
    out_.sim_task = run_.task->name;
    out_.task_seed = scene_->task_seed();
    out_.start = scene_->start_poses();
    event(EventKind::Mark, 0,
          "sim task " + run_.task->name + " seed " + std::to_string(out_.task_seed));
  }

  const RobotStep& rest = scene_->rest();
  measured_.position_rad = rest.position_rad;
  measured_.effort_nm = rest.effort_nm;
  armed_ = guard_.arm(measured_);
  // The reading at t = 0, so tick 0 has an encoder sample at (not only after) its time.
  first_wrist_ = scene_->wrist();
  live_.push_encoders(0, rest.encoder_rad, 0);
  live_.push_pose(0, *first_wrist_);
  command_ = rest.position_rad;
  if (armed_ != ArmResult::Armed) {  // nothing would reach the hand: say so, do not pretend
    end_ = RolloutEnd::GuardFault;
    out_.reason = "the guard did not arm (" + std::string(arm_result_name(armed_)) + ": " +
                  guard_.last_fault_reason() + ")";
  }
}

EpisodeRecord EpisodeRun::make_record() {
  EpisodeRecord r;
  r.started_ns = realtime_now_ns();
  r.uid = make_episode_uid(r.started_ns, static_cast<std::uint32_t>(run_.rng()));
  r.session_uid = run_.session.uid;
  r.kind = EpisodeKind::Rollout;
  r.task = run_.task ? run_.task->catalog_task : run_.o.task;
  if (run_.task) r.object = run_.task->object;
  r.operator_name = run_.o.operator_name;
  r.notes = "rollout of " + run_.policy.metadata().policy_id;
  if (run_.task)
    r.notes += " on sim task " + run_.task->name + ", seed " + std::to_string(scene_->task_seed());
  return r;
}

EpisodeHeader EpisodeRun::make_header() const {
  EpisodeHeader h;
  h.episode_uid = record_.uid;
  h.session_uid = record_.session_uid;
  h.kind = std::string(episode_kind_name(record_.kind));
  h.task = record_.task;
  h.object = record_.object;
  h.operator_name = record_.operator_name;
  h.rig = run_.o.rig;
  h.start_anchor = ClockAnchor::now();
  h.extra["rollout_policy"] = run_.pjson.dump();
  h.extra["rollout_seed"] = std::to_string(run_.o.seed);
  if (run_.task) {
    h.extra["rollout_scene"] = "sim task scene " + run_.task->scene.filename().string() +
                               " (the robot's copy; arm and hand driven by the policy)";
    add_task_header(h, *run_.task, scene_->task_seed(), scene_->start_poses(),
                    scene_->verdict() ? scene_->verdict()->detector : std::string());
  } else {
    h.extra["rollout_scene"] = "default sim robot scene (no task objects, no detector)";
  }
  h.extra["sim_clock"] = "sim time, paced to at most real time";
  return h;
}

void EpisodeRun::log_records(TimeNs sim_ns) {
  for (const InferenceRecord& r : executor_.take_records()) {
    latencies_.push_back(r.latency_ms);
    ++out_.inferences;
    event(EventKind::Mark, sim_ns, inference_record_text(r));
  }
}

void EpisodeRun::run(const CancelToken& cancel, const std::atomic<bool>* estop) {
  if (armed_ != ArmResult::Armed) return;
  Recorder& rec = *started_.recorder;
  for (std::uint64_t tick = 0; tick < run_.total_ticks && !rec.failed(); ++tick) {
    // Never ahead of the wall clock: inference latency costs sim time as it costs robot time.
    const auto t = std::chrono::nanoseconds(static_cast<TimeNs>(tick) * kNsPerMs);
    while (SteadyClock::now() - wall0_ < t)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    ticks_done_ = tick;
    if (!this->tick(tick, cancel, estop)) return;
    ticks_done_ = tick + 1;
  }
}

bool EpisodeRun::tick(std::uint64_t tick, const CancelToken& cancel,
                      const std::atomic<bool>* estop) {
  const TimeNs t = static_cast<TimeNs>(tick) * kNsPerMs;
  if (estop && estop->load()) {
    guard_.estop();
    end_ = RolloutEnd::EStopped;
    out_.reason = "e-stop";
    return false;
  }
  if (cancel.cancelled()) {
    end_ = RolloutEnd::Cancelled;
    out_.reason = "cancelled by the operator";
    return false;
  }
  if (run_.task && tick > 0 && tick % kVerdictCheckTicks == 0) {
    const std::optional<TaskVerdict> v = scene_->verdict();
    if (v && v->outcome == TaskOutcome::Success) {
      out_.reason = "detector success at " + std::to_string(static_cast<double>(t) * 1e-9) + " s";
      return false;
    }
  }
  const ExecutorCommand c = executor_.command_at(t);
  if (c.state == ExecutorState::Stopped) {
    end_ = RolloutEnd::PolicyStopped;
    out_.reason = c.stop_reason;
    return false;
  }
  if (c.state == ExecutorState::Holding) ++hold_ticks_;
  std::optional<Pose> wrist_target;
  if (c.state == ExecutorState::Running) {
    const DecodedAction a = decode_action(c.action, first_wrist_, run_.o.sample);
    guard_.submit(a.hand_command_rad, t);
    wrist_target = a.wrist_pose;
  }
  measured_.t = clock_.at(t);
  const GuardOutput g = guard_.tick(t, measured_);
  if (g.action == GuardAction::DisableHand || g.state == GuardState::Faulted) {
    end_ = g.state == GuardState::EStopped ? RolloutEnd::EStopped : RolloutEnd::GuardFault;
    out_.reason = guard_.last_fault_reason();
    return false;
  }
  Recorder& rec = *started_.recorder;
  if (g.send()) {
    command_ = g.command_rad;
    JointCommandSample cs;
    cs.t = clock_.at(t);
    cs.position_rad = command_;
    if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotCommands);
    rec.on_command(cs);
  }
  const RobotStep& s = scene_->step(command_, wrist_target);
  record_step(tick, s);
  render_and_observe(t + kNsPerMs);
  return true;
}

// The state after the 1 ms step of `tick`, at t + 1 ms.
void EpisodeRun::record_step(std::uint64_t tick, const RobotStep& s) {
  Recorder& rec = *started_.recorder;
  const TimeNs t = static_cast<TimeNs>(tick) * kNsPerMs;
  const TimeNs ts = t + kNsPerMs;
  measured_.position_rad = s.position_rad;
  measured_.effort_nm = s.effort_nm;
  EncoderSample e;
  e.t = clock_.at(ts);
  e.seq = static_cast<std::uint32_t>(tick);
  e.angle_rad = s.encoder_rad;
  if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotEncoders);
  rec.on_encoders(EncoderSide::Robot, e);
  JointStateSample js = measured_;
  js.t = clock_.at(ts);
  if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotJointState);
  rec.on_joint_state(js);
  const Pose wrist = scene_->wrist();
  if (tick % 10 == 0) {  // the arm's pose at 100 Hz, so a rollout exports and replays
    PoseSample ps;
    ps.t = clock_.at(t);
    ps.position_m = wrist.position_m;
    ps.orientation_wxyz = wrist.orientation_wxyz;
    wait_for_queue_room(rec, StreamKind::WristPose);
    rec.on_pose(ps);
  }
  live_.push_encoders(ts, s.encoder_rad, 0);
  live_.push_pose(ts, wrist);
}

void EpisodeRun::render_and_observe(TimeNs ts) {
  Recorder& rec = *started_.recorder;
  while (next_frame_ns_ <= ts) {
    run_.renderer->render(scene_->data(), bgr_);
    FrameSample f;
    f.t = clock_.at(next_frame_ns_);
    f.frame_index = frame_index_++;
    f.width = bgr_.cols;
    f.height = bgr_.rows;
    f.bgr = std::make_shared<std::vector<std::uint8_t>>(bgr_.data,
                                                        bgr_.data + bgr_.total() * bgr_.elemSize());
    live_.push_frame(next_frame_ns_, {f.bgr->data(), f.width, f.height, 0, PixelOrder::Bgr});
    wait_for_queue_room(rec, StreamKind::Fisheye);
    rec.on_frame(f);
    next_frame_ns_ = static_cast<TimeNs>(frame_index_) * run_.frame_period_ns;
  }
  while (live_.ready(next_k_)) {
    PolicyObservation obs;
    obs.step = next_k_;
    obs.prompt = run_.o.prompt;
    live_.build(next_k_, obs.sample);
    executor_.observe(std::move(obs), ts);
    ++next_k_;
  }
  log_records(ts);
}

// The detector's verdict on the robot's scene as far as the rollout got: an event, the header's
// stream of record (events) and, once filed, the catalog's success label.
void EpisodeRun::judge(TimeNs t_end) {
  if (!run_.task) return;
  out_.verdict = scene_->verdict();
  if (out_.verdict) event(EventKind::Label, t_end, task_verdict_text(*out_.verdict));
}

RolloutEpisode EpisodeRun::file() {
  // Ending: the hand keeps its last checked command (an e-stop already disabled it). A stop
  // does not wait for a hung server: an inference in flight is interrupted.
  if ((end_ == RolloutEnd::Cancelled || end_ == RolloutEnd::EStopped) &&
      executor_.request_in_flight())
    run_.policy.interrupt();
  const TimeNs t_end = static_cast<TimeNs>(ticks_done_) * kNsPerMs;
  log_records(t_end);
  out_.end = end_;
  judge(t_end);
  event(EventKind::Label, t_end,
        "rollout " + std::string(rollout_end_name(end_)) +
            (out_.reason.empty() ? std::string() : ": " + out_.reason));
  event(EventKind::Stop, t_end, record_.uid);
  out_.sim_duration_s = static_cast<double>(t_end) * 1e-9;
  out_.policy_steps = next_k_;
  out_.hold_s = static_cast<double>(hold_ticks_) * 1e-3;
  out_.latency_p50_ms = percentile(latencies_, 0.50);
  out_.latency_p99_ms = percentile(latencies_, 0.99);
  out_.sim_instabilities = scene_->instability_count();

  Recorder& rec = *started_.recorder;
  std::string error;
  bool closed = true;
  EpisodeFooter footer;
  try {
    footer = rec.stop();
  } catch (const std::exception& ex) {
    error = ex.what();
    closed = false;
  }
  const bool failed = rec.failed();
  const std::string failure = failed ? rec.failure() : std::string();
  started_.recorder.reset();
  for (const auto& s : footer.streams) {
    out_.dropped += s.dropped;
    if (s.stream == std::string(stream_name(StreamKind::Fisheye))) out_.frames = s.written;
  }
  const SettledEpisode settled = settle_episode_files(
      run_.store, run_.catalog, record_.uid, std::move(started_.staged),
      closed ? FilesClosed::Cleanly : FilesClosed::NotClosed,
      failed ? EpisodeStatus::Recovered : EpisodeStatus::Complete, realtime_now_ns());
  out_.folder = settled.folder;
  if (settled.status == EpisodeStatus::Recording)
    throw IoError("episode " + record_.uid + " could not be closed (" + error + "; " +
                  settled.error + ")");
  const PolicyMetadata& m = run_.policy.metadata();
  std::string notes = record_.notes + rollout_end_note(m, rollout_end_name(end_), out_.reason);
  if (out_.sim_instabilities > 0)
    notes +=
        "; the simulation went unstable " + std::to_string(out_.sim_instabilities) + " time(s)";
  if (out_.verdict) {
    run_.catalog.set_success(record_.uid, out_.verdict->outcome == TaskOutcome::Success);
    notes += "; success label by " + task_verdict_text(*out_.verdict);
  } else {
    notes += "; no task detector on the default robot scene: label S/F by hand";
  }
  run_.catalog.set_notes(record_.uid, notes);
  out_.wall_s = std::chrono::duration<double>(SteadyClock::now() - wall0_).count();
  if (failed) throw IoError("episode " + record_.uid + ": recorder failed: " + failure);
  return out_;
}

}  // namespace

std::string_view rollout_end_name(RolloutEnd end) {
  switch (end) {
    case RolloutEnd::Completed:
      return "completed";
    case RolloutEnd::PolicyStopped:
      return "policy stopped";
    case RolloutEnd::GuardFault:
      return "guard fault";
    case RolloutEnd::EStopped:
      return "e-stopped";
    case RolloutEnd::Cancelled:
      return "cancelled";
    case RolloutEnd::OperatorStopped:
      return "stopped by the operator";
  }
  return "unknown";
}

void RolloutOptions::validate() const {
  if (episodes < 1) throw ConfigError("rollout: episodes must be >= 1");
  if (!(duration_s > 0.0 && duration_s <= 3600.0))
    throw ConfigError("rollout: duration " + std::to_string(duration_s) + " s is not in (0, 3600]");
  seedumi::validate(sample);
  chunks.validate();
  if (!condition.empty() && condition != "T" && condition != "P-" && condition != "P+")
    throw ConfigError("rollout: condition '" + condition + "' is not T, P- or P+");
}

std::optional<TaskSpec> rollout_task(const RolloutOptions& o) {
  if (o.sim_task) return o.sim_task;
  if (o.task.empty() || o.task.find('/') != std::string::npos) return std::nullopt;
  const std::filesystem::path file = default_task_file(o.task);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  return load_task_spec(file);
}

RolloutReport run_sim_rollouts(EpisodeStore& store, Catalog& catalog, Policy& policy,
                               const RolloutOptions& o, CancelToken cancel,
                               const std::atomic<bool>* estop, const RolloutProgress& progress) {
  o.validate();
  check_action_width(policy, o.sample);
  RunSetup run{store, catalog, policy, o, rollout_task(o), {}, {}, policy_json(policy, o),
               {},    {},      0,      0};
  run.rng.seed(static_cast<std::uint32_t>(o.seed * 2654435761u + 7));
  run.session.started_ns = realtime_now_ns();
  run.session.uid = make_session_uid(run.session.started_ns, static_cast<std::uint32_t>(run.rng()));
  run.session.station = "rollout " + policy.metadata().policy_id;
  run.session.operator_name = o.operator_name;
  run.frame_period_ns = static_cast<TimeNs>(std::llround(1e9 / o.sample.fps));
  const double duration_s = run.task ? run.task->duration_s : o.duration_s;
  run.total_ticks = static_cast<std::uint64_t>(std::llround(duration_s * 1000.0));
  catalog.create_session(run.session);
  RolloutReport report;
  report.session_uid = run.session.uid;

  for (int i = 0; i < o.episodes && !cancel.cancelled(); ++i) {
    EpisodeRun episode(run, i);
    episode.run(cancel, estop);
    const RolloutEpisode out = episode.file();
    report.render_mode = run.render_mode;
    if (out.verdict && out.verdict->outcome == TaskOutcome::Success) ++report.successes;
    report.episodes.push_back(out);
    if (progress) progress(out, i + 1, o.episodes);
    if (out.end == RolloutEnd::Cancelled) report.cancelled = true;
    if (out.end == RolloutEnd::EStopped || out.end == RolloutEnd::PolicyStopped ||
        out.end == RolloutEnd::GuardFault)
      break;  // the operator looks before the next rollout
  }
  if (cancel.cancelled()) report.cancelled = true;
  catalog.end_session(run.session.uid, realtime_now_ns());
  return report;
}

}  // namespace seedumi
