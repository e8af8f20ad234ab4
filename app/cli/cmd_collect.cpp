// seedumi collect: records task demonstrations on the simulated rig, in
// lockstep with the fisheye (app/pipelines/collect), each labelled by the
// task's success detector. Ctrl-C stops after the episode in progress.
//   seedumi collect --task spray|ball|wipe --method human --episodes N [--seed S]
//                   [--catalog DIR] [--rig FILE] [--no-video] [--json]

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/cli_context.hpp"
#include "app/pipelines/collect/collect_task.hpp"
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
};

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
      {"wall_s", e.wall_s}};
}

int run_collect(GlobalOptions global, const CollectCliOptions& o) {
  if (o.method != "human")
    throw ConfigError("--method " + o.method + ": only 'human' (the virtual operator) for now");
  if (o.episodes < 1) throw ConfigError("--episodes must be >= 1");
  if (!o.catalog_dir.empty()) global.data_dir = o.catalog_dir;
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

  CliContext ctx(global);
  CancelWatch watch("collect: interrupted, stopping after the episode in progress");
  const CollectReport report = collect_task_demos(
      ctx.store(), ctx.catalog(), copts, watch.token(),
      [](const CollectedEpisode& e, int done, int total) {
        std::cerr << "[" << done << "/" << total << "] " << e.uid << " seed " << e.seed << "  "
                  << task_outcome_name(e.verdict.outcome) << "  " << e.verdict.reason << "  ("
                  << e.frames << " frames, " << e.sim_duration_s << " s sim, " << e.wall_s
                  << " s wall)" << std::endl;
      });
  double mean_s = 0.0;
  for (const auto& e : report.episodes) mean_s += e.sim_duration_s;
  if (!report.episodes.empty()) mean_s /= static_cast<double>(report.episodes.size());
  const double rtf = report.wall_s > 0 ? report.sim_s / report.wall_s : 0.0;
  if (global.json) {
    nlohmann::json episodes = nlohmann::json::array();
    for (const auto& e : report.episodes) episodes.push_back(episode_json(e));
    std::cout << nlohmann::json{{"data", ctx.root().path().string()},
                                {"task", copts.task.name},
                                {"catalog_task", copts.task.catalog_task},
                                {"method", o.method},
                                {"seed", o.seed},
                                {"session_uid", report.session_uid},
                                {"episodes", report.episodes.size()},
                                {"successes", report.successes},
                                {"success_rate", report.success_rate()},
                                {"mean_duration_s", mean_s},
                                {"wall_s", report.wall_s},
                                {"real_time_factor", rtf},
                                {"render", report.render_mode},
                                {"cancelled", report.cancelled},
                                {"results", episodes}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("%s: %d/%zu successful (%.0f %%), mean %.2f s, wall %.1f s (%.2fx real time)%s\n",
                copts.task.name.c_str(), report.successes, report.episodes.size(),
                report.success_rate() * 100.0, mean_s, report.wall_s, rtf,
                report.cancelled ? ", cancelled" : "");
  }
  return report.cancelled ? 130 : 0;
}

}  // namespace

void add_collect_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<CollectCliOptions>();
  auto* cmd = app.add_subcommand(
      "collect", "record task demonstrations on the sim rig, labelled by the task's detector");
  cmd->add_option("--task", opts->task, "spray | ball | wipe (resources/sim/tasks/, docs/TASKS.md)")
      ->required();
  cmd->add_option("--method", opts->method, "human: the virtual operator performs each demo");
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
