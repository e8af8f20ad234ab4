// seedumi collect: records task demonstrations on the simulated rig, in
// lockstep with the fisheye (app/pipelines/collect), each labelled by the
// task's success detector. Ctrl-C stops after the episode in progress.
//   seedumi collect --task spray|ball|wipe --method human|teleop --episodes N [--seed S]
//                   [--mapping UID] [--catalog DIR] [--rig FILE] [--no-video] [--json]
// --method teleop: the virtual operator teleoperates the robot hand through a learned mapping
// (--mapping, else the catalog's active mapping of rig 'sim'); the robot side is recorded.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/cli_context.hpp"
#include "app/pipelines/collect/collect_task.hpp"
#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/errors.hpp"
#include "drivers/rig/rig_config.hpp"
#include "drivers/sim/mujoco_model.hpp"

namespace seedumi::cli {
namespace {

struct CollectCliOptions {
  std::string task;
  std::string method = "human";
  int episodes = 1;
  std::uint64_t seed = 1;
  std::string catalog_dir;
  std::string rig;
  bool no_video = false;
  std::string codec;
  std::string mapping_uid;
};

// The rig whose active mapping a teleop run takes: the task rigs share the sim rig's hand and
// exoskeleton units, so its calibration is theirs.
constexpr const char* kMappingRig = "sim";

// --mapping, else the catalog's active mapping; the sim's ideal inverse is `seedumi teleop`'s
// debug choice only, not a way to collect condition-T data.
std::unique_ptr<TeleopMapper> teleop_mapper(CliContext& ctx, const CollectCliOptions& o) {
  std::string uid = o.mapping_uid;
  if (uid == "ideal" || uid == "sim-ideal-debug")
    throw ConfigError("--mapping " + uid +
                      ": the sim's ideal mapping is a debug choice of `seedumi teleop` only; "
                      "collect teleoperation through a learned mapping (seedumi calibrate all)");
  if (uid.empty()) {
    const std::optional<MappingRecord> active = ctx.catalog().active_mapping(kMappingRig);
    if (!active)
      throw ConfigError("collect --method teleop: the catalog at " + ctx.root().path().string() +
                        " has no active mapping of rig '" + kMappingRig +
                        "'; run `seedumi calibrate all --rig sim --save --activate` or pass "
                        "--mapping UID");
    uid = active->uid;
  }
  return load_learned_teleop_mapper(ctx.root(), ctx.catalog(), uid);
}

nlohmann::json to_json(const LatencySummary& s) {
  return {{"count", s.count}, {"p50_ms", s.p50_ms}, {"p99_ms", s.p99_ms}, {"max_ms", s.max_ms}};
}

// A run's latency from its episodes' (each episode's loop keeps its own histograms): the median
// of the episodes' p50 and the highest p99 and max, counts summed.
LatencySummary over_episodes(const CollectReport& r, LatencySummary TeleopStats::*figure) {
  std::vector<double> p50;
  LatencySummary out;
  for (const CollectedEpisode& e : r.episodes) {
    if (!e.teleop || ((*e.teleop).*figure).count == 0) continue;
    const LatencySummary& s = (*e.teleop).*figure;
    p50.push_back(s.p50_ms);
    out.count += s.count;
    out.p99_ms = std::max(out.p99_ms, s.p99_ms);
    out.max_ms = std::max(out.max_ms, s.max_ms);
  }
  if (p50.empty()) return out;
  std::sort(p50.begin(), p50.end());
  out.p50_ms = p50[p50.size() / 2];
  return out;
}

nlohmann::json teleop_json(const TeleopStats& s, const LatencySummary& step_wall) {
  return {{"state", std::string(teleop_state_name(s.state))},
          {"stop_reason", s.stop_reason},
          {"sample_to_command", to_json(s.sample_to_command)},
          {"command_to_response", to_json(s.command_to_response)},
          {"sample_to_response", to_json(s.sample_to_response)},
          {"response_onsets", s.response_onsets},
          {"step_wall", to_json(step_wall)},
          {"commands_sent", s.commands_sent},
          {"stream_losses", s.stream_losses},
          {"guard_faults", s.guard.counters.faults}};
}

nlohmann::json run_latency_json(const CollectReport& r) {
  nlohmann::json configured = nullptr;
  if (r.latency)
    configured = {{"hand_transport_delay_ms", r.latency->hand_transport_delay_ms},
                  {"servo_delay_ms", r.latency->servo_delay_ms}};
  return {{"clock", "sim (lockstep); step_wall is the loop step's wall-clock cost"},
          {"configured", configured},
          {"sample_to_command", to_json(over_episodes(r, &TeleopStats::sample_to_command))},
          {"command_to_response", to_json(over_episodes(r, &TeleopStats::command_to_response))},
          {"sample_to_response", to_json(over_episodes(r, &TeleopStats::sample_to_response))},
          {"step_wall", to_json(r.step_wall)}};
}

// The task file a rig file names as its human_encoders config.
TaskSpec task_of_rig(const std::filesystem::path& rig_file) {
  const RigConfig rig = load_rig_config(rig_file);
  const RoleSpec* role = rig.role(RigRole::HumanEncoders);
  if (!role || role->driver != "sim" || !role->params.has("config"))
    throw ConfigError(rig_file.string() +
                      ": a task rig's human_encoders role is the sim driver with a task file as "
                      "its config");
  std::filesystem::path file = role->params.string("config");
  if (file.is_relative()) file = rig.base_dir() / file;
  return load_task_spec(file);
}

nlohmann::json episode_json(const CollectedEpisode& e) {
  return {
      {"uid", e.uid},
      {"folder", e.folder.string()},
      {"seed", e.seed},
      {"status", std::string(episode_status_name(e.status))},
      {"success", e.verdict.outcome == TaskOutcome::Success},
      {"detector", e.verdict.detector},
      {"metric", {{e.verdict.metric_name, e.verdict.metric}, {"threshold", e.verdict.threshold}}},
      {"reason", e.verdict.reason},
      {"duration_s", e.sim_duration_s},
      {"frames", e.frames},
      {"encoder_samples", e.encoder_samples},
      {"dropped", e.dropped},
      {"wall_s", e.wall_s},
      {"teleop", e.teleop ? teleop_json(*e.teleop, e.step_wall) : nlohmann::json(nullptr)}};
}

void print_progress(const CollectedEpisode& e, int done, int total) {
  std::cerr << "[" << done << "/" << total << "] " << e.uid << " seed " << e.seed << "  "
            << task_outcome_name(e.verdict.outcome) << "  " << e.verdict.reason << "  (" << e.frames
            << " frames, " << e.sim_duration_s << " s sim, " << e.wall_s << " s wall)";
  if (e.teleop)
    std::cerr << "  teleop: sample->response p50 " << e.teleop->sample_to_response.p50_ms
              << " ms (n " << e.teleop->sample_to_response.count << "), "
              << teleop_state_name(e.teleop->state);
  std::cerr << std::endl;
}

// The pipeline's options from the flags; ConfigError naming a bad flag.
CollectOptions collect_options(const CollectCliOptions& o) {
  if (o.method != "human" && o.method != "teleop")
    throw ConfigError("--method " + o.method +
                      ": 'human' (the virtual operator's own demo) or 'teleop' (it teleoperates "
                      "the robot hand through a learned mapping)");
  if (o.method == "human" && !o.mapping_uid.empty())
    throw ConfigError("--mapping is for --method teleop");
  if (o.episodes < 1) throw ConfigError("--episodes must be >= 1");
  const std::filesystem::path rig_file =
      o.rig.empty() ? default_resources_dir() / "rigs" / ("sim-task-" + o.task + ".json")
                    : std::filesystem::path(o.rig);
  CollectOptions copts;
  copts.task = task_of_rig(rig_file);
  if (!o.task.empty() && copts.task.name != o.task)
    throw ConfigError(rig_file.string() + " runs task '" + copts.task.name + "', not '" + o.task +
                      "'");
  copts.episodes = o.episodes;
  copts.seed = o.seed;
  copts.rig = rig_file.stem().string();
  copts.video = o.no_video ? CollectVideo::Off : CollectVideo::Record;
  copts.codec = o.codec;
  return copts;
}

struct RunTotals {
  double mean_s = 0.0;
  double real_time_factor = 0.0;
};

RunTotals totals_of(const CollectReport& report) {
  RunTotals t;
  for (const auto& e : report.episodes) t.mean_s += e.sim_duration_s;
  if (!report.episodes.empty()) t.mean_s /= static_cast<double>(report.episodes.size());
  t.real_time_factor = report.wall_s > 0 ? report.sim_s / report.wall_s : 0.0;
  return t;
}

void print_json(const CliContext& ctx, const CollectCliOptions& o, const CollectOptions& copts,
                const CollectReport& report) {
  const RunTotals t = totals_of(report);
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& e : report.episodes) episodes.push_back(episode_json(e));
  const bool teleop = copts.method == CollectMethod::Teleop;
  std::cout << nlohmann::json{{"data", ctx.root().path().string()},
                              {"task", copts.task.name},
                              {"catalog_task", copts.task.catalog_task},
                              {"method", o.method},
                              {"seed", o.seed},
                              {"session_uid", report.session_uid},
                              {"episodes", report.episodes.size()},
                              {"successes", report.successes},
                              {"success_rate", report.success_rate()},
                              {"mean_duration_s", t.mean_s},
                              {"wall_s", report.wall_s},
                              {"real_time_factor", t.real_time_factor},
                              {"render", report.render_mode},
                              {"cancelled", report.cancelled},
                              {"mapping_uid", report.mapping_uid},
                              {"latency", teleop ? run_latency_json(report) : nullptr},
                              {"results", episodes}}
                   .dump(2)
            << std::endl;
}

void print_text(const CollectCliOptions& o, const CollectOptions& copts,
                const CollectReport& report) {
  const RunTotals t = totals_of(report);
  std::printf(
      "%s (%s): %d/%zu successful (%.0f %%), mean %.2f s, wall %.1f s (%.2fx real "
      "time)%s\n",
      copts.task.name.c_str(), o.method.c_str(), report.successes, report.episodes.size(),
      report.success_rate() * 100.0, t.mean_s, report.wall_s, t.real_time_factor,
      report.cancelled ? ", cancelled" : "");
  if (copts.method != CollectMethod::Teleop) return;
  const LatencySummary c = over_episodes(report, &TeleopStats::sample_to_command);
  const LatencySummary r = over_episodes(report, &TeleopStats::sample_to_response);
  std::printf(
      "  mapping %s; sim clock: sample->command p50 %.3f p99 %.3f ms, "
      "sample->response p50 %.3f p99 %.3f ms (n %llu); loop step wall p50 %.3f "
      "p99 %.3f ms\n",
      report.mapping_uid.c_str(), c.p50_ms, c.p99_ms, r.p50_ms, r.p99_ms,
      static_cast<unsigned long long>(r.count), report.step_wall.p50_ms, report.step_wall.p99_ms);
}

int run_collect(GlobalOptions global, const CollectCliOptions& o) {
  CollectOptions copts = collect_options(o);
  if (!o.catalog_dir.empty()) global.data_dir = o.catalog_dir;
  CliContext ctx(global);
  std::unique_ptr<TeleopMapper> mapper;
  if (o.method == "teleop") {
    mapper = teleop_mapper(ctx, o);  // before anything is recorded: a bad uid records nothing
    copts.method = CollectMethod::Teleop;
    copts.teleop.mapper = mapper.get();
  }
  CancelWatch watch("collect: interrupted, stopping after the episode in progress");
  const CollectReport report =
      collect_task_demos(ctx.store(), ctx.catalog(), copts, watch.token(), print_progress);
  if (global.json)
    print_json(ctx, o, copts, report);
  else
    print_text(o, copts, report);
  return report.cancelled ? 130 : 0;
}

}  // namespace

void add_collect_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<CollectCliOptions>();
  auto* cmd = app.add_subcommand(
      "collect", "record task demonstrations on the sim rig, labelled by the task's detector");
  cmd->add_option("--task", opts->task, "spray | ball | wipe (resources/sim/tasks/, docs/TASKS.md)")
      ->required();
  cmd->add_option("--method", opts->method,
                  "human: the virtual operator performs each demo; teleop: it teleoperates the "
                  "robot hand through a learned mapping");
  cmd->add_option("--mapping", opts->mapping_uid,
                  "teleop: the catalog mapping to drive with (default: the active one)");
  cmd->add_option("--episodes", opts->episodes, "how many demonstrations");
  cmd->add_option("--seed", opts->seed, "seed of the run: start poses and operator variation");
  cmd->add_option("--catalog", opts->catalog_dir, "data root holding the catalog (as --data)");
  cmd->add_option("--rig", opts->rig,
                  "task rig file (default resources/rigs/sim-task-<task>.json)");
  cmd->add_flag("--no-video", opts->no_video, "do not render or record the fisheye");
  cmd->add_option("--codec", opts->codec, "FFmpeg video encoder (default libx264)");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_collect(g, *opts); }; });
}

}  // namespace seedumi::cli
