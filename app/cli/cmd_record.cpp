// seedumi record: records episodes from the rig, with live health on stderr.
// SIGINT / SIGTERM stop the episode in progress cleanly (nothing is lost).

#include <cmath>
#include <iostream>

#include "app/cli/cli_context.hpp"
#include "app/cli/json_views.hpp"
#include "app/cli/stop_signals.hpp"
#include "core/errors.hpp"
#include "core/recorder/recording_controller.hpp"
#include "drivers/registry/live_rig.hpp"

namespace seedumi::cli {
namespace {

struct RecordOptions {
  double seconds = 5.0;
  int episodes = 1;
  double gap_s = 0.0;
  std::string kind = "human_demo";
  std::string task = "airpods_insertion";
  std::string object;
  std::string operator_name;
  std::string rig = "sim";
  bool no_video = false;
  int flush_ms = 100;
  std::string codec;
};

std::string health_line(const HealthReport& h) {
  std::string line;
  for (const auto& s : h.streams) {
    if (s.nominal_rate_hz <= 0) continue;
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s %.0fHz drop %llu | ", s.name.c_str(), s.rate_hz,
                  static_cast<unsigned long long>(s.dropped));
    line += buf;
  }
  return line;
}

int run_record(const GlobalOptions& global, const RecordOptions& o) {
  if (!(o.seconds > 0) || !std::isfinite(o.seconds)) throw ConfigError("--seconds must be > 0");
  if (o.episodes < 1) throw ConfigError("--episodes must be >= 1");
  const auto kind = episode_kind_from_name(o.kind);
  if (!kind) throw ConfigError("unknown --kind '" + o.kind + "'");
  install_stop_signals();

  CliContext ctx(global);
  for (const auto& r : ctx.recovered_at_start()) {
    std::cerr << "recovered episode " << r.uid << " -> " << r.folder.string() << "\n";
  }
  StreamHub hub;
  RecorderOptions ropts;
  ropts.flush_interval_ms = o.flush_ms;
  ropts.video = o.no_video ? VideoMode::Off : VideoMode::Record;
  if (!o.codec.empty()) ropts.video_config.codec = o.codec;
  LiveRig rig(o.rig, hub, o.no_video ? CameraUse::Off : CameraUse::On);
  if (!rig.has_camera()) ropts.video = VideoMode::Off;
  RecordingController controller(ctx.store(), ctx.catalog(), hub, ropts, "cli", rig.name());
  rig.start();

  nlohmann::json results = nlohmann::json::array();
  HealthMonitor monitor;
  monitor.poll(hub);  // the first report then has a span to measure rates over
  bool cancelled = false;
  int exit_code = 0;
  for (int e = 0; e < o.episodes && !cancelled; ++e) {
    EpisodeRequest req;
    req.kind = *kind;
    req.task = o.task;
    req.object = o.object;
    req.operator_name = o.operator_name;
    const std::string uid = controller.start_episode(req);
    std::cerr << "started episode " << uid << " at monotonic_ns "
              << controller.current_started_monotonic_ns() << std::endl;
    const TimeNs end_ns = controller.current_started_monotonic_ns() + TimeNs(o.seconds * 1e9);
    TimeNs next_report = monotonic_now_ns() + kNsPerSecond;
    while (monotonic_now_ns() < end_ns) {
      if (interrupted_within(20)) {
        cancelled = true;
        std::cerr << "interrupted: stopping episode " << uid << " cleanly\n";
        break;
      }
      if (!controller.recorder_failure().empty()) break;
      if (monotonic_now_ns() >= next_report) {
        const auto h = monitor.poll(hub);
        const double elapsed =
            double(monotonic_now_ns() - controller.current_started_monotonic_ns()) * 1e-9;
        std::cerr << "[" << uid << " " << int(elapsed) << "/" << int(o.seconds) << " s] "
                  << health_line(h) << std::endl;
        next_report += kNsPerSecond;
      }
    }
    const auto summary = controller.stop_episode();
    std::cerr << "stopped episode " << uid << " (" << episode_status_name(summary.status) << ", "
              << summary.folder.string() << ")" << std::endl;
    if (!summary.error.empty()) {
      std::cerr << "seedumi: error: recording of " << uid << " stopped: " << summary.error << "\n";
      exit_code = 2;
    }
    results.push_back(to_json(summary));
    if (exit_code != 0) break;
    if (o.gap_s > 0 && e + 1 < o.episodes && interrupted_within(int(o.gap_s * 1000)))
      cancelled = true;
  }
  rig.stop();
  if (global.json) {
    std::cout << nlohmann::json{{"data", ctx.root().path().string()},
                                {"session_uid", controller.session_uid()},
                                {"episodes", results},
                                {"cancelled", cancelled}}
                     .dump(2)
              << std::endl;
  } else {
    for (const auto& r : results) {
      std::cout << r["uid"].get<std::string>() << "  " << r["status"].get<std::string>() << "  "
                << r["folder"].get<std::string>() << "\n";
    }
  }
  return exit_code;
}

}  // namespace

void add_record_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<RecordOptions>();
  auto* cmd = app.add_subcommand("record", "record episodes from the rig");
  cmd->add_option("--seconds", opts->seconds, "length of each episode in seconds");
  cmd->add_option("--episodes", opts->episodes, "how many episodes, back to back");
  cmd->add_option("--gap", opts->gap_s, "seconds between episodes");
  cmd->add_option("--kind", opts->kind,
                  "human_demo | robot_replay | babbling | teleoperation | rollout");
  cmd->add_option("--task", opts->task, "task name (see seedumi list --tasks)");
  cmd->add_option("--object", opts->object, "object name");
  cmd->add_option("--operator", opts->operator_name, "operator name");
  cmd->add_option("--rig", opts->rig,
                  "sim (default), synthetic, or a rig file (resources/rigs/*.json)");
  cmd->add_flag("--no-video", opts->no_video, "do not record the fisheye camera");
  cmd->add_option("--flush-ms", opts->flush_ms, "episode file flush interval in ms")
      ->check(CLI::Range(10, 1000));
  cmd->add_option("--codec", opts->codec, "FFmpeg video encoder (default libx264)");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_record(g, *opts); }; });
}

}  // namespace seedumi::cli
