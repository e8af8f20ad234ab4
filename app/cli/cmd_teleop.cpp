// seedumi teleop: the teleoperation loop (app/pipelines/teleop/) on a live rig, through a learned
// mapping of the catalog; prints the measured latency and the guard's events, and with --record
// records a `teleoperation` episode that names the mapping. SIGINT / SIGTERM end it cleanly.
#include "app/cli/cmd_teleop.hpp"

#include <cmath>
#include <iostream>

#include "app/cli/stop_signals.hpp"
#include "app/pipelines/teleop/teleop_runner.hpp"
#include "core/errors.hpp"
#include "core/recorder/recording_controller.hpp"
#include "drivers/registry/all_drivers.hpp"
#include "drivers/registry/external_drive.hpp"
#include "drivers/registry/live_rig.hpp"
#include "drivers/rig/rig_factory.hpp"

namespace seedumi::cli {
namespace {

struct TeleopCliOptions {
  std::string mapping_uid;
  bool sim_ideal_debug = false;
  double duration_s = 10.0;
  std::string catalog_dir;
  bool record = false;
  std::string rig = "sim";
  std::string task = "airpods_insertion";
  std::string object;
  std::string operator_name;
  bool no_video = false;
  double stream_timeout_ms = 50.0;
  double transport_delay_ms = -1.0;  // < 0: the rig's own setting
  double servo_delay_ms = -1.0;
};

nlohmann::json to_json(const LatencySummary& s) {
  return {{"count", s.count}, {"p50_ms", s.p50_ms}, {"p99_ms", s.p99_ms}, {"max_ms", s.max_ms}};
}

nlohmann::json to_json(const GuardStatus& g) {
  const GuardCounters& c = g.counters;
  return {{"state", std::string(guard_state_name(g.state))},
          {"last_fault", std::string(fault_kind_name(g.last_fault))},
          {"last_fault_reason", g.last_fault_reason},
          {"submitted", c.submitted},
          {"sent", c.sent},
          {"clamped", c.clamped},
          {"step_limited", c.step_limited},
          {"holds", c.holds},
          {"rejected_nonfinite", c.rejected_nonfinite},
          {"rejected_while_stopped", c.rejected_while_stopped},
          {"faults", c.faults},
          {"estops", c.estops},
          {"text", format_guard_status(g)}};
}

void print_text(const TeleopStats& s, double seconds) {
  const auto line = [](const char* name, const LatencySummary& l) {
    std::printf("  %-22s p50 %8.3f ms  p99 %8.3f ms  max %8.3f ms  (n %llu)\n", name, l.p50_ms,
                l.p99_ms, l.max_ms, static_cast<unsigned long long>(l.count));
  };
  std::printf("teleop %.1f s through %s (%s): %s\n", seconds, s.mapping_uid.c_str(),
              std::string(teleop_mapping_name(s.mapping)).c_str(),
              std::string(teleop_state_name(s.state)).c_str());
  line("sample->command", s.sample_to_command);
  line("  inference", s.inference);
  line("  studio added", s.studio_added);
  line("command->response", s.command_to_response);
  line("sample->response", s.sample_to_response);
  std::printf("  human samples %llu, commands sent %llu, unmapped %llu, stream losses %llu\n",
              static_cast<unsigned long long>(s.human_samples),
              static_cast<unsigned long long>(s.commands_sent),
              static_cast<unsigned long long>(s.unmapped_samples),
              static_cast<unsigned long long>(s.stream_losses));
  std::printf("  guard: %s\n", format_guard_status(s.guard).c_str());
  if (!s.stop_reason.empty()) std::printf("  stopped: %s\n", s.stop_reason.c_str());
}

void check_flags(const TeleopCliOptions& o) {
  if (!(o.duration_s > 0) || !std::isfinite(o.duration_s))
    throw ConfigError("--duration-s must be > 0");
  if (o.mapping_uid.empty() && !o.sim_ideal_debug)
    throw ConfigError("give --mapping UID (a P- or P+ mapping of the catalog)");
  if (!o.mapping_uid.empty() && o.sim_ideal_debug)
    throw ConfigError("--mapping and --debug-sim-ideal-mapping exclude each other");
  if (!(o.stream_timeout_ms > 0)) throw ConfigError("--stream-timeout-ms must be > 0");
}

struct RunOutcome {
  double ran_s = 0;
  bool interrupted = false;
};

// Until the duration ends, Ctrl-C, an e-stop, the guard stopping or the recorder failing;
// a one-line report every second on stderr.
RunOutcome wait_for_end(const TeleopLoop& loop, const RecordingController* controller,
                        double duration_s) {
  const TimeNs start_ns = monotonic_now_ns();
  const TimeNs end_ns = start_ns + static_cast<TimeNs>(duration_s * 1e9);
  TimeNs next_report = start_ns + kNsPerSecond;
  RunOutcome out;
  while (monotonic_now_ns() < end_ns) {
    if (interrupted_within(20)) {
      out.interrupted = true;
      std::cerr << "interrupted: stopping teleoperation cleanly\n";
      break;
    }
    const TeleopState s = loop.state();
    if (s == TeleopState::EStopped || s == TeleopState::GuardStopped) break;
    if (controller && !controller->recorder_failure().empty()) break;
    if (monotonic_now_ns() >= next_report) {
      std::cerr << "[teleop " << (monotonic_now_ns() - start_ns) / kNsPerSecond << " s] "
                << format_teleop_stats(loop.stats()) << std::endl;
      next_report += kNsPerSecond;
    }
  }
  out.ran_s = static_cast<double>(monotonic_now_ns() - start_ns) * 1e-9;
  return out;
}

nlohmann::json report_json(const TeleopStats& s, const std::string& rig, const RunOutcome& run,
                           const std::optional<SimLatencyParams>& latency,
                           const nlohmann::json& episode) {
  nlohmann::json configured = nullptr;
  if (latency)
    configured = {{"hand_transport_delay_ms", latency->hand_transport_delay_ms},
                  {"servo_delay_ms", latency->servo_delay_ms}};
  return {{"rig", rig},
          {"mapping_uid", s.mapping_uid},
          {"mapping", std::string(teleop_mapping_name(s.mapping))},
          {"duration_s", run.ran_s},
          {"state", std::string(teleop_state_name(s.state))},
          {"stop_reason", s.stop_reason},
          {"configured_latency", configured},
          {"latency",
           {{"sample_to_command", to_json(s.sample_to_command)},
            {"inference", to_json(s.inference)},
            {"studio_added", to_json(s.studio_added)},
            {"command_to_response", to_json(s.command_to_response)},
            {"sample_to_response", to_json(s.sample_to_response)}}},
          {"human_samples", s.human_samples},
          {"robot_samples", s.robot_samples},
          {"mapped_commands", s.mapped_commands},
          {"unmapped_samples", s.unmapped_samples},
          {"commands_sent", s.commands_sent},
          {"arm_targets_sent", s.arm_targets_sent},
          {"stream_losses", s.stream_losses},
          {"resumes", s.resumes},
          {"guard", to_json(s.guard)},
          {"episode", episode},
          {"interrupted", run.interrupted}};
}

int run_teleop(GlobalOptions global, const TeleopCliOptions& o) {
  check_flags(o);
  if (!o.catalog_dir.empty()) global.data_dir = o.catalog_dir;
  install_stop_signals();
  CliContext ctx(global);

  RigConfig config = rig_config_for(o.rig);
  const std::optional<SimLatencyParams> latency =
      drive_robot_externally(config, {o.transport_delay_ms, o.servo_delay_ms});
  // The mapping loads before any device starts, so a bad uid moves nothing.
  std::unique_ptr<TeleopMapper> mapper =
      o.sim_ideal_debug ? sim_ideal_debug_mapper(kDefaultRobotExoSeed)
                        : load_learned_teleop_mapper(ctx.root(), ctx.catalog(), o.mapping_uid);

  StreamHub hub;
  TeleopTap tap(&hub, HumanInput::FromRig);
  LiveRig live(std::move(config), tap, o.no_video || !o.record ? CameraUse::Off : CameraUse::On);
  Rig* rig = live.rig();
  if (!rig || !rig->hand() || !rig->encoders(EncoderSide::Human))
    throw ConfigError("teleop: rig '" + live.name() +
                      "' has no robot hand or no human exoskeleton; teleoperation needs both");
  TeleopOptions topts;
  topts.human_stream_timeout_ns = static_cast<TimeNs>(o.stream_timeout_ms * 1e6);
  TeleopLoop loop(*mapper, *rig->hand(), rig->arm().get(), topts);
  tap.attach(&loop);

  RecorderOptions ropts;
  ropts.video = live.has_camera() ? VideoMode::Record : VideoMode::Off;
  std::optional<RecordingController> controller;
  if (o.record) controller.emplace(ctx.store(), ctx.catalog(), hub, ropts, "teleop", live.name());

  live.start();
  TeleopRunner runner(loop);
  runner.start();
  std::string episode_uid;
  if (controller) {
    EpisodeRequest req;
    req.kind = EpisodeKind::Teleoperation;
    req.task = o.task;
    req.object = o.object;
    req.operator_name = o.operator_name;
    if (mapper->kind() == TeleopMapping::Learned) req.mapping_uid = mapper->uid();
    req.notes = "teleoperation through " + mapper->uid() + " (" +
                std::string(teleop_mapping_name(mapper->kind())) + ")";
    episode_uid = controller->start_episode(req);
    std::cerr << "recording teleoperation episode " << episode_uid << std::endl;
  }
  const RunOutcome run = wait_for_end(loop, controller ? &*controller : nullptr, o.duration_s);
  runner.stop(run.interrupted ? "interrupted" : "duration reached");
  nlohmann::json episode = nullptr;
  int exit_code = 0;
  if (controller) {
    const EpisodeSummary summary = controller->stop_episode();
    episode = {{"uid", summary.uid},
               {"status", std::string(episode_status_name(summary.status))},
               {"folder", summary.folder.string()},
               {"mapping_uid", mapper->kind() == TeleopMapping::Learned ? mapper->uid() : ""},
               {"error", summary.error}};
    if (!summary.error.empty()) exit_code = 2;
  }
  live.stop();
  const TeleopStats s = loop.stats();
  if (s.state == TeleopState::GuardStopped || s.state == TeleopState::EStopped) exit_code = 2;

  if (global.json) {
    std::cout << report_json(s, live.name(), run, latency, episode).dump(2) << std::endl;
  } else {
    print_text(s, run.ran_s);
    if (latency)
      std::printf("  configured: hand transport %.1f ms, servo %.1f ms\n",
                  latency->hand_transport_delay_ms, latency->servo_delay_ms);
    if (!episode.is_null())
      std::printf("episode %s  %s  %s\n", episode["uid"].get<std::string>().c_str(),
                  episode["status"].get<std::string>().c_str(),
                  episode["folder"].get<std::string>().c_str());
  }
  return exit_code;
}

}  // namespace

void add_teleop_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<TeleopCliOptions>();
  auto* cmd = app.add_subcommand(
      "teleop", "teleoperate the robot through a learned mapping (condition T), docs/TELEOP.md");
  cmd->add_option("--mapping", opts->mapping_uid, "the catalog mapping (P- or P+) to drive with");
  cmd->add_flag("--debug-sim-ideal-mapping", opts->sim_ideal_debug,
                "debugging only: the simulator's ideal mapping instead of a learned one");
  cmd->add_option("--duration-s", opts->duration_s, "how long to teleoperate, in seconds");
  cmd->add_option("--catalog", opts->catalog_dir, "data folder holding the catalog (as --data)");
  cmd->add_flag("--record", opts->record, "record a teleoperation episode");
  cmd->add_option("--rig", opts->rig, "sim (default) or a rig file (resources/rigs/*.json)");
  cmd->add_option("--task", opts->task, "task of the recorded episode");
  cmd->add_option("--object", opts->object, "object of the recorded episode");
  cmd->add_option("--operator", opts->operator_name, "operator of the recorded episode");
  cmd->add_flag("--no-video", opts->no_video, "do not record the fisheye camera");
  cmd->add_option("--stream-timeout-ms", opts->stream_timeout_ms,
                  "human stream watchdog: hold after this long without a sample");
  cmd->add_option("--transport-delay-ms", opts->transport_delay_ms,
                  "sim: host -> hand link delay (default: the rig's, 2 ms)");
  cmd->add_option("--servo-delay-ms", opts->servo_delay_ms,
                  "sim: hand controller delay (default: the rig's, 3 ms)");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_teleop(g, *opts); }; });
}

}  // namespace seedumi::cli
