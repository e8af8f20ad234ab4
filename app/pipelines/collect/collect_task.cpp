#include "app/pipelines/collect/collect_task.hpp"

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>

#include "app/pipelines/collect/lockstep_demo.hpp"
#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/errors.hpp"
#include "core/recorder/episode_lifecycle.hpp"
#include "drivers/sim/rig_engine.hpp"
#include "drivers/sim_camera/fisheye_renderer.hpp"

namespace seedumi {
namespace {

// The human method: the virtual operator's own demo, its scene recorded and judged.
class HumanDemo final : public LockstepDemo {
 public:
  HumanDemo(const TaskSpec& task, std::uint64_t seed) : engine_(task, seed) {}
  std::uint64_t seed() const override { return engine_.seed(); }
  const std::vector<TaskStartPose>& start_poses() const override { return engine_.start_poses(); }
  const std::map<std::string, double>& operator_draws() const override {
    return engine_.operator_draws();
  }
  std::string detector_name() const override { return std::string(engine_.detector_name()); }
  void add_header_fields(EpisodeHeader&) const override {}
  const mjModel& scene_model() const override { return engine_.model(); }
  const mjData& scene_data() const override { return engine_.data(); }
  std::uint64_t ticks() const override { return engine_.ticks(); }
  std::uint64_t total_ticks() const override { return engine_.total_ticks(); }
  void begin(Recorder&, const SimClock&) override {}
  std::optional<std::string> tick(Recorder& rec, const SimClock& clock) override {
    const TaskTickOutput& t = engine_.tick();
    EncoderSample h = t.human;
    h.t = clock.at(t.device_ns);
    if (engine_.ticks() % 1024 == 0) wait_for_queue_room(rec, StreamKind::HumanEncoders);
    rec.on_encoders(EncoderSide::Human, h);
    if (t.has_pose) {
      PoseSample p = t.pose;
      p.t = clock.at(t.device_ns);
      if (engine_.ticks() % 1000 == 0) wait_for_queue_room(rec, StreamKind::WristPose);
      rec.on_pose(p);
    }
    return t.phase_label;
  }
  TaskVerdict verdict() const override { return engine_.verdict(); }
  void finish(CollectedEpisode&) override {}
  StreamKind encoder_stream() const override { return StreamKind::HumanEncoders; }

 private:
  TaskEngine engine_;
};

std::unique_ptr<LockstepDemo> make_demo(const CollectOptions& o, int index,
                                        LatencyRecorder& run_step_wall) {
  if (o.method == CollectMethod::Teleop) return make_teleop_demo(o, index, run_step_wall);
  return std::make_unique<HumanDemo>(o.task, episode_seed(o.seed, index));
}

nlohmann::json start_json(const LockstepDemo& demo) {
  nlohmann::json poses = nlohmann::json::array();
  for (const TaskStartPose& p : demo.start_poses()) {
    poses.push_back({{"body", p.body}, {"position_m", p.position_m}, {"yaw_rad", p.yaw_rad}});
  }
  return poses;
}

EpisodeHeader make_header(const EpisodeRecord& record, const CollectOptions& o,
                          const LockstepDemo& demo) {
  EpisodeHeader h;
  h.episode_uid = record.uid;
  h.session_uid = record.session_uid;
  h.kind = std::string(episode_kind_name(record.kind));
  h.task = record.task;
  h.object = record.object;
  h.operator_name = record.operator_name;
  h.rig = o.rig;
  h.mapping_uid = record.mapping_uid;
  h.start_anchor = ClockAnchor::now();
  h.extra["sim_task"] = o.task.name;
  h.extra["sim_task_file"] = o.task.file.filename().string();
  h.extra["sim_task_seed"] = std::to_string(demo.seed());
  h.extra["sim_task_start"] = start_json(demo).dump();
  h.extra["sim_task_operator"] = nlohmann::json(demo.operator_draws()).dump();
  h.extra["sim_task_detector"] = demo.detector_name();
  h.extra["sim_clock"] = "lockstep: every timestamp is sim time (host = episode start + sim time)";
  demo.add_header_fields(h);
  return h;
}

std::string verdict_text(const TaskVerdict& v) {
  return "detector " + v.detector + ": " + std::string(task_outcome_name(v.outcome)) + " (" +
         v.reason + ")";
}

EpisodeRecord make_record(const CollectOptions& o, const std::string& session_uid,
                          std::uint64_t seed, std::mt19937& rng) {
  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, static_cast<std::uint32_t>(rng()));
  record.session_uid = session_uid;
  record.task = o.task.catalog_task;
  record.object = o.task.object;
  record.operator_name = o.operator_name;
  record.notes = "sim task " + o.task.name + ", seed " + std::to_string(seed);
  if (o.method == CollectMethod::Teleop) {
    record.kind = EpisodeKind::Teleoperation;
    // Only a catalog mapping is one to name (the debug inverse is not in the catalog).
    if (o.teleop.mapper->kind() == TeleopMapping::Learned)
      record.mapping_uid = o.teleop.mapper->uid();
    record.notes += ", teleoperated through " + o.teleop.mapper->uid() + " (" +
                    std::string(teleop_mapping_name(o.teleop.mapper->kind())) + ")";
  } else {
    record.kind = EpisodeKind::HumanDemo;
  }
  return record;
}

// The fisheye in lockstep: frame k shows the newest state not after k / fps
// (SimFisheyeCamera's rule), rendered before the simulation moves past it.
class LockstepVideo {
 public:
  LockstepVideo(FisheyeRenderer* renderer, TimeNs frame_period_ns, Recorder& rec, SimClock clock)
      : renderer_(renderer), frame_period_ns_(frame_period_ns), rec_(rec), clock_(clock) {}
  void render_due(const LockstepDemo& demo) {
    const TimeNs end_ns = static_cast<TimeNs>(demo.total_ticks()) * kNsPerMs;
    while (renderer_ && next_frame_ns_ < demo.time_ns() + kNsPerMs && next_frame_ns_ <= end_ns) {
      renderer_->render(demo.scene_data(), bgr_);
      FrameSample f;
      f.t = clock_.at(demo.time_ns());
      f.frame_index = frame_index_++;
      f.width = bgr_.cols;
      f.height = bgr_.rows;
      f.bgr = std::make_shared<std::vector<std::uint8_t>>(
          bgr_.data, bgr_.data + bgr_.total() * bgr_.elemSize());
      wait_for_queue_room(rec_, StreamKind::Fisheye);
      rec_.on_frame(f);
      next_frame_ns_ = static_cast<TimeNs>(frame_index_) * frame_period_ns_;
    }
  }

 private:
  FisheyeRenderer* renderer_;
  TimeNs frame_period_ns_;
  Recorder& rec_;
  SimClock clock_;
  cv::Mat bgr_;
  std::uint64_t frame_index_ = 0;
  TimeNs next_frame_ns_ = 0;
};

// What one run keeps across episodes.
struct RunState {
  const CollectOptions& o;
  EpisodeStore& store;
  Catalog& catalog;
  CancelToken cancel;
  std::mt19937 rng;
  SessionRecord session;
  std::unique_ptr<FisheyeRenderer> renderer;
  LatencyRecorder step_wall;
};

void ensure_renderer(RunState& run, const LockstepDemo& demo, CollectReport& report) {
  if (run.o.video == CollectVideo::Off) {
    report.render_mode = "off";
    return;
  }
  if (run.renderer) return;
  // Every episode of a task shares the scene, so one renderer (and one GL context) serves them
  // all.
  run.renderer = std::make_unique<FisheyeRenderer>(demo.scene_model(), FisheyeRendererConfig{});
  report.render_mode = run.renderer->mode() == RenderMode::OpenGl
                           ? "opengl (" + run.renderer->backend_description() + ")"
                           : "degraded (" + run.renderer->backend_description() + ")";
}

RecorderOptions recorder_options(const CollectOptions& o, const FisheyeRenderer* renderer) {
  RecorderOptions ropts;
  ropts.video = o.video == CollectVideo::Record ? VideoMode::Record : VideoMode::Off;
  if (renderer) {
    ropts.video_config.width = renderer->intrinsics().width;
    ropts.video_config.height = renderer->intrinsics().height;
    ropts.video_config.nominal_fps = o.fps;
  }
  if (!o.codec.empty()) ropts.video_config.codec = o.codec;
  return ropts;
}

// Steps the demo to its end (or a cancel, checked every 100 ms of sim time); true when cancelled.
bool run_ticks(RunState& run, LockstepDemo& demo, Recorder& rec, const SimClock& clock) {
  const TimeNs frame_period_ns = static_cast<TimeNs>(std::llround(1e9 / run.o.fps));
  LockstepVideo video(run.renderer.get(), frame_period_ns, rec, clock);
  demo.begin(rec, clock);
  video.render_due(demo);
  while (!demo.done() && !rec.failed()) {
    if (demo.ticks() % 100 == 0 && run.cancel.cancelled()) return true;
    if (const std::optional<std::string> label = demo.tick(rec, clock))
      record_sim_event(rec, clock, EventKind::Mark, demo.time_ns(), "operator: " + *label);
    video.render_due(demo);
  }
  return false;
}

// Closes the files and files the episode and its verdict in the catalog; the recorder's failure,
// if it failed (the caller reports the episode, then throws).
std::string file_episode(RunState& run, const EpisodeRecord& record, StartedEpisode started,
                         StreamKind encoders, bool cancelled, CollectedEpisode& out) {
  Recorder& rec = *started.recorder;
  std::string error;
  bool closed = true;
  EpisodeFooter footer;
  try {
    footer = rec.stop();
  } catch (const std::exception& e) {
    error = e.what();
    closed = false;
  }
  const std::string failure = rec.failed() ? rec.failure() : "";
  started.recorder.reset();
  for (const auto& s : footer.streams) {
    out.dropped += s.dropped;
    if (s.stream == std::string(stream_name(StreamKind::Fisheye))) out.frames = s.written;
    if (s.stream == std::string(stream_name(encoders))) out.encoder_samples = s.written;
  }
  const SettledEpisode settled = settle_episode_files(
      run.store, run.catalog, record.uid, std::move(started.staged),
      closed ? FilesClosed::Cleanly : FilesClosed::NotClosed,
      !failure.empty() || cancelled ? EpisodeStatus::Recovered : EpisodeStatus::Complete,
      realtime_now_ns());
  out.status = settled.status;
  out.folder = settled.folder;
  if (settled.status == EpisodeStatus::Recording)
    throw IoError("episode " + record.uid + " could not be closed (" + error + "; " +
                  settled.error + ")");
  run.catalog.set_success(record.uid, out.verdict.outcome == TaskOutcome::Success);
  run.catalog.set_notes(record.uid, record.notes + "; success label by " +
                                        verdict_text(out.verdict) +
                                        (cancelled ? "; cancelled before the end" : ""));
  return failure;
}

// One episode, start to filing; `cancelled` tells whether a cancel cut it short.
CollectedEpisode collect_episode(RunState& run, int index, CollectReport& report, bool& cancelled) {
  const CollectOptions& o = run.o;
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<LockstepDemo> demo = make_demo(o, index, run.step_wall);
  ensure_renderer(run, *demo, report);
  const EpisodeRecord record = make_record(o, run.session.uid, demo->seed(), run.rng);
  const EpisodeHeader header = make_header(record, o, *demo);
  const RecorderOptions ropts = recorder_options(o, run.renderer.get());
  StartedEpisode started =
      start_episode_files(run.store, run.catalog, record, [&](const std::filesystem::path& dir) {
        return std::make_shared<Recorder>(dir, header, ropts);
      });
  Recorder& rec = *started.recorder;
  const SimClock clock{monotonic_now_ns()};
  record_sim_event(rec, clock, EventKind::Start, 0, record.uid);
  record_sim_event(rec, clock, EventKind::Mark, 0,
                   "sim task " + o.task.name + " seed " + std::to_string(demo->seed()));
  cancelled = run_ticks(run, *demo, rec, clock);

  CollectedEpisode out;
  out.uid = record.uid;
  out.seed = demo->seed();
  out.verdict = demo->verdict();
  record_sim_event(rec, clock, EventKind::Label, demo->time_ns(), verdict_text(out.verdict));
  record_sim_event(rec, clock, EventKind::Stop, demo->time_ns(), record.uid);
  out.sim_duration_s = static_cast<double>(demo->time_ns()) * 1e-9;
  demo->finish(out);
  const std::string failure =
      file_episode(run, record, std::move(started), demo->encoder_stream(), cancelled, out);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!failure.empty()) {
    report.episodes.push_back(out);
    throw IoError("episode " + record.uid + ": recorder failed: " + failure);
  }
  return out;
}

void check_options(const CollectOptions& o) {
  if (o.episodes < 1) throw ConfigError("collect: --episodes must be >= 1");
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw ConfigError("collect: fps must be in (0, 240]");
  if (o.method == CollectMethod::Teleop && !o.teleop.mapper)
    throw ConfigError("collect: the teleop method needs a learned mapping");
}

}  // namespace

std::uint64_t episode_seed(std::uint64_t seed, int index) {
  // The live rig's and the rollouts' rule, so a collected episode i and rollout i share a start.
  return task_episode_seed(seed, static_cast<std::uint64_t>(index));
}

CollectReport collect_task_demos(EpisodeStore& store, Catalog& catalog, const CollectOptions& o,
                                 CancelToken cancel, const CollectProgress& progress) {
  check_options(o);
  CollectReport report;
  RunState run{o,
               store,
               catalog,
               cancel,
               std::mt19937(static_cast<std::uint32_t>(o.seed * 2654435761u + 1)),
               {},
               {},
               {}};
  run.session.started_ns = realtime_now_ns();
  run.session.uid = make_session_uid(run.session.started_ns, static_cast<std::uint32_t>(run.rng()));
  run.session.station = "collect " + o.task.name;
  run.session.operator_name = o.operator_name;
  catalog.create_session(run.session);
  report.session_uid = run.session.uid;
  if (o.method == CollectMethod::Teleop) {
    report.mapping_uid = o.teleop.mapper->uid();
    report.latency = teleop_latency(o);
  }

  const auto wall_start = std::chrono::steady_clock::now();
  for (int i = 0; i < o.episodes && !cancel.cancelled(); ++i) {
    bool cancelled = false;
    const CollectedEpisode out = collect_episode(run, i, report, cancelled);
    report.sim_s += out.sim_duration_s;
    if (out.verdict.outcome == TaskOutcome::Success) ++report.successes;
    report.episodes.push_back(out);
    if (progress) progress(out, i + 1, o.episodes);
    if (cancelled) report.cancelled = true;
  }
  if (cancel.cancelled()) report.cancelled = true;
  if (o.method == CollectMethod::Teleop) report.step_wall = run.step_wall.summary();
  catalog.end_session(run.session.uid, realtime_now_ns());
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace seedumi
