#include "app/pipelines/collect/collect_task.hpp"

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>

#include "core/errors.hpp"
#include "core/recorder/episode_lifecycle.hpp"
#include "core/recorder/lockstep_recording.hpp"
#include "drivers/sim_camera/fisheye_renderer.hpp"

namespace seedumi {
namespace {

nlohmann::json start_json(const TaskEngine& engine) {
  nlohmann::json poses = nlohmann::json::array();
  for (const TaskStartPose& p : engine.start_poses()) {
    poses.push_back({{"body", p.body}, {"position_m", p.position_m}, {"yaw_rad", p.yaw_rad}});
  }
  return poses;
}

EpisodeHeader make_header(const EpisodeRecord& record, const CollectOptions& o,
                          const TaskEngine& engine) {
  EpisodeHeader h;
  h.episode_uid = record.uid;
  h.session_uid = record.session_uid;
  h.kind = std::string(episode_kind_name(record.kind));
  h.task = record.task;
  h.object = record.object;
  h.operator_name = record.operator_name;
  h.rig = o.rig;
  h.start_anchor = ClockAnchor::now();
  h.extra["sim_task"] = o.task.name;
  h.extra["sim_task_file"] = o.task.file.filename().string();
  h.extra["sim_task_seed"] = std::to_string(engine.seed());
  h.extra["sim_task_start"] = start_json(engine).dump();
  h.extra["sim_task_operator"] = nlohmann::json(engine.operator_draws()).dump();
  h.extra["sim_task_detector"] = std::string(engine.detector_name());
  h.extra["sim_clock"] = "lockstep: every timestamp is sim time (host = episode start + sim time)";
  return h;
}

std::string verdict_text(const TaskVerdict& v) {
  return "detector " + v.detector + ": " + std::string(task_outcome_name(v.outcome)) + " (" +
         v.reason + ")";
}

}  // namespace

std::uint64_t episode_seed(std::uint64_t seed, int index) {
  // splitmix64 of (seed, index): neighbouring run seeds share no episode.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return (z ^ (z >> 31)) & 0x7FFFFFFFFFFFull;
}

CollectReport collect_task_demos(EpisodeStore& store, Catalog& catalog, const CollectOptions& o,
                                 CancelToken cancel, const CollectProgress& progress) {
  if (o.episodes < 1) throw ConfigError("collect: --episodes must be >= 1");
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw ConfigError("collect: fps must be in (0, 240]");
  const TimeNs frame_period_ns = static_cast<TimeNs>(std::llround(1e9 / o.fps));
  CollectReport report;
  std::mt19937 rng(static_cast<std::uint32_t>(o.seed * 2654435761u + 1));
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng()));
  session.station = "collect " + o.task.name;
  session.operator_name = o.operator_name;
  catalog.create_session(session);
  report.session_uid = session.uid;

  const auto wall_start = std::chrono::steady_clock::now();
  std::unique_ptr<FisheyeRenderer> renderer;
  cv::Mat bgr;
  for (int i = 0; i < o.episodes && !cancel.cancelled(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    TaskEngine engine(o.task, episode_seed(o.seed, i));
    if (o.video == CollectVideo::Record && !renderer) {
      // Every episode of a task shares the scene, so one renderer (and one GL context) serves them
      // all.
      renderer = std::make_unique<FisheyeRenderer>(engine.model(), FisheyeRendererConfig{});
      report.render_mode = renderer->mode() == RenderMode::OpenGl
                               ? "opengl (" + renderer->backend_description() + ")"
                               : "degraded (" + renderer->backend_description() + ")";
    }
    if (o.video == CollectVideo::Off) report.render_mode = "off";

    EpisodeRecord record;
    record.started_ns = realtime_now_ns();
    record.uid = make_episode_uid(record.started_ns, static_cast<std::uint32_t>(rng()));
    record.session_uid = session.uid;
    record.kind = EpisodeKind::HumanDemo;
    record.task = o.task.catalog_task;
    record.object = o.task.object;
    record.operator_name = o.operator_name;
    record.notes = "sim task " + o.task.name + ", seed " + std::to_string(engine.seed());
    RecorderOptions ropts;
    ropts.video = o.video == CollectVideo::Record ? VideoMode::Record : VideoMode::Off;
    if (renderer) {
      ropts.video_config.width = renderer->intrinsics().width;
      ropts.video_config.height = renderer->intrinsics().height;
      ropts.video_config.nominal_fps = o.fps;
    }
    if (!o.codec.empty()) ropts.video_config.codec = o.codec;
    const EpisodeHeader header = make_header(record, o, engine);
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
    event(EventKind::Mark, 0, "sim task " + o.task.name + " seed " + std::to_string(engine.seed()));

    CollectedEpisode out;
    out.uid = record.uid;
    out.seed = engine.seed();
    std::uint64_t frame_index = 0;
    TimeNs next_frame_ns = 0;
    const auto render_due = [&] {
      // Frame k shows the newest state not after k / fps (SimFisheyeCamera's rule).
      while (renderer && next_frame_ns < engine.time_ns() + kNsPerMs &&
             next_frame_ns <= static_cast<TimeNs>(engine.total_ticks()) * kNsPerMs) {
        renderer->render(engine.data(), bgr);
        auto pixels = std::make_shared<std::vector<std::uint8_t>>(
            bgr.data, bgr.data + bgr.total() * bgr.elemSize());
        FrameSample f;
        f.t = clock.at(engine.time_ns());
        f.frame_index = frame_index++;
        f.width = bgr.cols;
        f.height = bgr.rows;
        f.bgr = std::move(pixels);
        wait_for_queue_room(rec, StreamKind::Fisheye);
        rec.on_frame(f);
        next_frame_ns = static_cast<TimeNs>(frame_index) * frame_period_ns;
      }
    };
    render_due();
    bool cancelled = false;
    while (!engine.done() && !rec.failed()) {
      if (engine.ticks() % 100 == 0 && cancel.cancelled()) {
        cancelled = true;
        break;
      }
      const TaskTickOutput& t = engine.tick();
      EncoderSample h = t.human;
      h.t = clock.at(t.device_ns);
      if (engine.ticks() % 1024 == 0) wait_for_queue_room(rec, StreamKind::HumanEncoders);
      rec.on_encoders(EncoderSide::Human, h);
      if (t.has_pose) {
        PoseSample p = t.pose;
        p.t = clock.at(t.device_ns);
        if (engine.ticks() % 1000 == 0) wait_for_queue_room(rec, StreamKind::WristPose);
        rec.on_pose(p);
      }
      if (t.phase_label) event(EventKind::Mark, t.device_ns, "operator: " + *t.phase_label);
      render_due();
    }
    out.verdict = engine.verdict();
    event(EventKind::Label, engine.time_ns(), verdict_text(out.verdict));
    event(EventKind::Stop, engine.time_ns(), record.uid);
    out.sim_duration_s = static_cast<double>(engine.time_ns()) * 1e-9;

    std::string error;
    bool closed = true;
    EpisodeFooter footer;
    try {
      footer = rec.stop();
    } catch (const std::exception& e) {
      error = e.what();
      closed = false;
    }
    const bool failed = rec.failed();
    started.recorder.reset();
    for (const auto& s : footer.streams) {
      out.dropped += s.dropped;
      if (s.stream == std::string(stream_name(StreamKind::Fisheye))) out.frames = s.written;
      if (s.stream == std::string(stream_name(StreamKind::HumanEncoders)))
        out.encoder_samples = s.written;
    }
    const SettledEpisode settled = settle_episode_files(
        store, catalog, record.uid, std::move(started.staged),
        closed ? FilesClosed::Cleanly : FilesClosed::NotClosed,
        failed || cancelled ? EpisodeStatus::Recovered : EpisodeStatus::Complete,
        realtime_now_ns());
    out.status = settled.status;
    out.folder = settled.folder;
    if (settled.status == EpisodeStatus::Recording)
      throw IoError("episode " + record.uid + " could not be closed (" + error + "; " +
                    settled.error + ")");
    catalog.set_success(record.uid, out.verdict.outcome == TaskOutcome::Success);
    catalog.set_notes(record.uid, record.notes + "; success label by " + verdict_text(out.verdict) +
                                      (cancelled ? "; cancelled before the end" : ""));
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.sim_s += out.sim_duration_s;
    if (out.verdict.outcome == TaskOutcome::Success) ++report.successes;
    report.episodes.push_back(out);
    if (progress) progress(out, i + 1, o.episodes);
    if (cancelled) report.cancelled = true;
    if (failed) throw IoError("episode " + record.uid + ": recorder failed: " + rec.failure());
  }
  if (cancel.cancelled()) report.cancelled = true;
  catalog.end_session(session.uid, realtime_now_ns());
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace seedumi
