#include "app/pipelines/rollout/sim_rollout.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/errors.hpp"
#include "core/policy/live_observation.hpp"
#include "core/policy/policy_executor.hpp"
#include "core/recorder/episode_lifecycle.hpp"
#include "core/recorder/lockstep_recording.hpp"
#include "core/recorder/recorder.hpp"
#include "core/safety/command_guard.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim_camera/fisheye_renderer.hpp"

namespace seedumi {
namespace {

using SteadyClock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

// The guard for policy commands at the hand's 1 kHz: one target per tick while a chunk covers
// the step; three missed ticks and the guard holds.
CommandGuardConfig rollout_guard_config() {
  CommandGuardConfig c;
  c.command_period_ns = kNsPerMs;
  c.missed_periods_to_hold = 3;
  return c;
}

nlohmann::json policy_json(const Policy& policy, const RolloutOptions& o) {
  const PolicyMetadata& m = policy.metadata();
  nlohmann::json reported =
      nlohmann::json::parse(m.raw_json.empty() ? "{}" : m.raw_json, nullptr, false);
  return {
      {"kind", m.kind},
      {"policy_id", m.policy_id},
      {"checkpoint_hash", m.checkpoint_hash},
      {"backbone", m.backbone},
      {"condition", o.condition},
      {"mapping", o.mapping},
      {"execution", o.chunks.mode == ChunkExecution::TemporalEnsemble ? "temporal_ensemble"
                                                                      : "receding_horizon"},
      {"ensemble_decay", o.chunks.ensemble_decay},
      {"execute_steps", o.chunks.execute_steps},
      {"fps", o.sample.fps},
      {"image", std::to_string(o.sample.image_width) + "x" + std::to_string(o.sample.image_height)},
      {"reported", reported.is_discarded() ? nlohmann::json(m.raw_json) : reported}};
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

RolloutReport run_sim_rollouts(EpisodeStore& store, Catalog& catalog, Policy& policy,
                               const RolloutOptions& o, CancelToken cancel,
                               const std::atomic<bool>* estop, const RolloutProgress& progress) {
  o.validate();
  const std::size_t width = action_width(o.sample);
  if (policy.metadata().action_width != 0 && policy.metadata().action_width != width)
    throw ConfigError("rollout: the policy's actions are " +
                      std::to_string(policy.metadata().action_width) +
                      " wide, the sample options make them " + std::to_string(width));
  RolloutReport report;
  std::mt19937 rng(static_cast<std::uint32_t>(o.seed * 2654435761u + 7));
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng()));
  session.station = "rollout " + policy.metadata().policy_id;
  session.operator_name = o.operator_name;
  catalog.create_session(session);
  report.session_uid = session.uid;
  const TimeNs frame_period_ns = static_cast<TimeNs>(std::llround(1e9 / o.sample.fps));
  const auto total_ticks = static_cast<std::uint64_t>(std::llround(o.duration_s * 1000.0));
  const Pose identity{};  // the sim rig has no wrist tracker: the wrist stays at the origin
  const nlohmann::json pjson = policy_json(policy, o);

  for (int i = 0; i < o.episodes && !cancel.cancelled(); ++i) {
    const auto wall0 = SteadyClock::now();
    SimRobot robot;
    FisheyeRenderer renderer(robot.hand().model(), FisheyeRendererConfig{});
    report.render_mode = renderer.mode() == RenderMode::OpenGl
                             ? "opengl (" + renderer.backend_description() + ")"
                             : "degraded (" + renderer.backend_description() + ")";
    policy.reset();

    EpisodeRecord record;
    record.started_ns = realtime_now_ns();
    record.uid = make_episode_uid(record.started_ns, static_cast<std::uint32_t>(rng()));
    record.session_uid = session.uid;
    record.kind = EpisodeKind::Rollout;
    record.task = o.task;
    record.operator_name = o.operator_name;
    record.notes = "rollout of " + policy.metadata().policy_id;
    RecorderOptions ropts;
    ropts.video = VideoMode::Record;
    ropts.video_config.width = renderer.intrinsics().width;
    ropts.video_config.height = renderer.intrinsics().height;
    ropts.video_config.nominal_fps = o.sample.fps;
    EpisodeHeader header;
    header.episode_uid = record.uid;
    header.session_uid = record.session_uid;
    header.kind = std::string(episode_kind_name(record.kind));
    header.task = record.task;
    header.operator_name = record.operator_name;
    header.rig = o.rig;
    header.start_anchor = ClockAnchor::now();
    header.extra["rollout_policy"] = pjson.dump();
    header.extra["rollout_seed"] = std::to_string(o.seed);
    header.extra["rollout_scene"] = "default sim robot scene (task scenes drive the operator)";
    header.extra["sim_clock"] = "sim time, paced to at most real time";
    StartedEpisode started =
        start_episode_files(store, catalog, record, [&](const std::filesystem::path& dir) {
          return std::make_shared<Recorder>(dir, header, ropts);
        });
    Recorder& rec = *started.recorder;
    const SimClock clock{monotonic_now_ns()};
    const auto event = [&](EventKind kind, TimeNs sim_ns, const std::string& text) {
      record_sim_event(rec, clock, kind, sim_ns, text);
    };
    event(EventKind::Start, 0, record.uid);

    RolloutEpisode out;
    out.uid = record.uid;
    CommandGuard guard(rollout_guard_config());
    LiveObservation live(o.sample, 0);
    PolicyExecutor executor(policy, {o.chunks, o.sample.fps});
    std::vector<double> latencies;
    const auto log_records = [&](TimeNs sim_ns) {
      for (const InferenceRecord& r : executor.take_records()) {
        latencies.push_back(r.latency_ms);
        ++out.inferences;
        event(EventKind::Mark, sim_ns,
              nlohmann::json{{"chunk_step", r.step},
                             {"sent_s", static_cast<double>(r.sent_ns) * 1e-9},
                             {"received_s", static_cast<double>(r.received_ns) * 1e-9},
                             {"latency_ms", r.latency_ms},
                             {"infer_ms", std::isfinite(r.infer_ms) ? nlohmann::json(r.infer_ms)
                                                                    : nlohmann::json(nullptr)},
                             {"horizon", r.horizon},
                             {"first_used_step", r.first_used_step}}
                  .dump());
      }
    };

    JointStateSample measured;
    const RobotStep& rest = robot.step(robot.last().position_rad);
    measured.position_rad = rest.position_rad;
    measured.effort_nm = rest.effort_nm;
    const ArmResult armed = guard.arm(measured);
    // The reading at t = 0, so tick 0 has an encoder sample at (not only after) its time.
    live.push_encoders(0, rest.encoder_rad, 0);
    live.push_pose(0, identity);
    JointVector command = rest.position_rad;
    cv::Mat bgr;
    std::uint64_t frame_index = 0;
    TimeNs next_frame_ns = 0;
    std::int64_t next_k = 0;
    std::uint64_t hold_ticks = 0;
    RolloutEnd end = RolloutEnd::Completed;
    std::uint64_t tick = 0;
    if (armed != ArmResult::Armed) {  // nothing would reach the hand: say so, do not pretend
      end = RolloutEnd::GuardFault;
      out.reason = "the guard did not arm (" + std::string(arm_result_name(armed)) + ": " +
                   guard.last_fault_reason() + ")";
      tick = total_ticks;
    }
    for (; tick < total_ticks && !rec.failed(); ++tick) {
      const TimeNs t = static_cast<TimeNs>(tick) * kNsPerMs;
      // Never ahead of the wall clock: inference latency costs sim time as it costs robot time.
      while (SteadyClock::now() - wall0 < std::chrono::nanoseconds(t))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      if (estop && estop->load()) {
        guard.estop();
        end = RolloutEnd::EStopped;
        out.reason = "e-stop";
        break;
      }
      if (cancel.cancelled()) {
        end = RolloutEnd::Cancelled;
        out.reason = "cancelled by the operator";
        break;
      }
      const ExecutorCommand c = executor.command_at(t);
      if (c.state == ExecutorState::Stopped) {
        end = RolloutEnd::PolicyStopped;
        out.reason = c.stop_reason;
        break;
      }
      if (c.state == ExecutorState::Holding) ++hold_ticks;
      if (c.state == ExecutorState::Running)
        guard.submit(decode_action(c.action, identity, o.sample).hand_command_rad, t);
      measured.t = clock.at(t);
      const GuardOutput g = guard.tick(t, measured);
      if (g.action == GuardAction::DisableHand || g.state == GuardState::Faulted) {
        end = g.state == GuardState::EStopped ? RolloutEnd::EStopped : RolloutEnd::GuardFault;
        out.reason = guard.last_fault_reason();
        break;
      }
      if (g.send()) {
        command = g.command_rad;
        JointCommandSample cs;
        cs.t = clock.at(t);
        cs.position_rad = command;
        if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotCommands);
        rec.on_command(cs);
      }
      const RobotStep& s = robot.step(command);
      const TimeNs ts = t + kNsPerMs;  // the state after this 1 ms step
      measured.position_rad = s.position_rad;
      measured.effort_nm = s.effort_nm;
      EncoderSample e;
      e.t = clock.at(ts);
      e.seq = static_cast<std::uint32_t>(tick);
      e.angle_rad = s.encoder_rad;
      if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotEncoders);
      rec.on_encoders(EncoderSide::Robot, e);
      JointStateSample js = measured;
      js.t = clock.at(ts);
      if (tick % 1024 == 0) wait_for_queue_room(rec, StreamKind::RobotJointState);
      rec.on_joint_state(js);
      if (tick % 10 == 0) {  // the (fixed) wrist at 100 Hz, so a rollout exports and replays
        PoseSample ps;
        ps.t = clock.at(t);
        wait_for_queue_room(rec, StreamKind::WristPose);
        rec.on_pose(ps);
      }
      live.push_encoders(ts, s.encoder_rad, 0);
      live.push_pose(ts, identity);
      while (next_frame_ns <= ts) {
        renderer.render(robot.hand().data(), bgr);
        FrameSample f;
        f.t = clock.at(next_frame_ns);
        f.frame_index = frame_index++;
        f.width = bgr.cols;
        f.height = bgr.rows;
        f.bgr = std::make_shared<std::vector<std::uint8_t>>(
            bgr.data, bgr.data + bgr.total() * bgr.elemSize());
        live.push_frame(next_frame_ns, {f.bgr->data(), f.width, f.height, 0, PixelOrder::Bgr});
        wait_for_queue_room(rec, StreamKind::Fisheye);
        rec.on_frame(f);
        next_frame_ns = static_cast<TimeNs>(frame_index) * frame_period_ns;
      }
      while (live.ready(next_k)) {
        PolicyObservation obs;
        obs.step = next_k;
        obs.prompt = o.prompt;
        live.build(next_k, obs.sample);
        executor.observe(std::move(obs), ts);
        ++next_k;
      }
      log_records(ts);
    }
    // Ending: the hand keeps its last checked command (an e-stop already disabled it). A stop
    // does not wait for a hung server: an inference in flight is interrupted.
    if ((end == RolloutEnd::Cancelled || end == RolloutEnd::EStopped) &&
        executor.request_in_flight())
      policy.interrupt();
    const TimeNs t_end = armed == ArmResult::Armed ? static_cast<TimeNs>(tick) * kNsPerMs : 0;
    log_records(t_end);
    out.end = end;
    event(EventKind::Label, t_end,
          "rollout " + std::string(rollout_end_name(end)) +
              (out.reason.empty() ? std::string() : ": " + out.reason));
    event(EventKind::Stop, t_end, record.uid);
    out.sim_duration_s = static_cast<double>(t_end) * 1e-9;
    out.policy_steps = next_k;
    out.hold_s = static_cast<double>(hold_ticks) * 1e-3;
    out.latency_p50_ms = percentile(latencies, 0.50);
    out.latency_p99_ms = percentile(latencies, 0.99);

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
    started.recorder.reset();
    for (const auto& s : footer.streams) {
      out.dropped += s.dropped;
      if (s.stream == std::string(stream_name(StreamKind::Fisheye))) out.frames = s.written;
    }
    const SettledEpisode settled = settle_episode_files(
        store, catalog, record.uid, std::move(started.staged),
        closed ? FilesClosed::Cleanly : FilesClosed::NotClosed,
        failed ? EpisodeStatus::Recovered : EpisodeStatus::Complete, realtime_now_ns());
    out.folder = settled.folder;
    if (settled.status == EpisodeStatus::Recording)
      throw IoError("episode " + record.uid + " could not be closed (" + error + "; " +
                    settled.error + ")");
    catalog.set_notes(record.uid,
                      record.notes + " (" + policy.metadata().backbone + ", checkpoint " +
                          policy.metadata().checkpoint_hash +
                          "); ended: " + std::string(rollout_end_name(end)) +
                          (out.reason.empty() ? std::string() : " (" + out.reason + ")") +
                          "; no task detector on the robot scene: label S/F by hand");
    out.wall_s = std::chrono::duration<double>(SteadyClock::now() - wall0).count();
    report.episodes.push_back(out);
    if (progress) progress(out, i + 1, o.episodes);
    if (end == RolloutEnd::Cancelled) report.cancelled = true;
    if (failed) throw IoError("episode " + record.uid + ": recorder failed: " + rec.failure());
    if (end == RolloutEnd::EStopped || end == RolloutEnd::PolicyStopped ||
        end == RolloutEnd::GuardFault)
      break;  // the operator looks before the next rollout
  }
  if (cancel.cancelled()) report.cancelled = true;
  catalog.end_session(session.uid, realtime_now_ns());
  return report;
}

}  // namespace seedumi
