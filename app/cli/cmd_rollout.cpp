// seedumi rollout: runs a policy on the sim rig, each run a `rollout` episode
// (app/pipelines/rollout); with --task spray|ball|wipe on that task's scene,
// judged by its detector. Ctrl-C ends the rollout in progress safely: the hand
// holds, the episode is closed and filed with why it ended. On a terminal, `e`
// or Esc is the e-stop (the hand is disabled at once; exit status 4).
//   seedumi rollout --policy ws://HOST:PORT | FILE.pt | replay:UID
//                   [--dataset DIR] [--task spray|ball|wipe|CATALOG_TASK]
//                   [--condition T|P-|P+] [--mapping UID|sim-ideal-debug] [--episodes N]
//                   [--seed S] [--duration-s S] [--execution ensemble|receding]
//                   [--execute-steps N] [--decay M] [--horizon H] [--prompt TEXT] [--json]
#include "app/cli/cmd_rollout.hpp"

#include <unistd.h>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/key_estop.hpp"
#include "app/pipelines/rollout/dataset_contract.hpp"
#include "app/pipelines/rollout/policy_factory.hpp"
#include "app/pipelines/rollout/replay_commands.hpp"
#include "app/pipelines/rollout/sim_rollout.hpp"
#include "app/pipelines/rollout/task_record.hpp"
#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

struct RolloutCliOptions {
  std::string policy;
  std::string dataset;
  std::string task;
  std::string condition;
  std::string mapping;  // replay of a human demo: the mapping that turns it into hand commands
  std::string prompt;
  int episodes = 1;
  std::uint64_t seed = 1;
  std::optional<double> duration_s;
  std::string execution = "receding";
  std::size_t execute_steps = 8;
  double decay = 0.01;
  std::size_t horizon = 16;
  std::optional<double> fps;
  std::optional<int> image_size;
};

nlohmann::json verdict_json(const std::optional<TaskVerdict>& v) {
  if (!v) return nullptr;
  return {{"success", v->outcome == TaskOutcome::Success},
          {"detector", v->detector},
          {"metric", {{v->metric_name, v->metric}, {"threshold", v->threshold}}},
          {"reason", v->reason}};
}

nlohmann::json episode_json(const RolloutEpisode& e) {
  return {{"uid", e.uid},
          {"folder", e.folder.string()},
          {"end", std::string(rollout_end_name(e.end))},
          {"reason", e.reason},
          {"sim_duration_s", e.sim_duration_s},
          {"wall_s", e.wall_s},
          {"policy_steps", e.policy_steps},
          {"inferences", e.inferences},
          {"latency_p50_ms", e.latency_p50_ms},
          {"latency_p99_ms", e.latency_p99_ms},
          {"hold_s", e.hold_s},
          {"frames", e.frames},
          {"dropped", e.dropped},
          {"sim_task", e.sim_task},
          {"task_seed", e.task_seed},
          {"start", task_start_json(e.start)},
          {"verdict", verdict_json(e.verdict)},
          {"sim_instabilities", e.sim_instabilities}};
}

// The command line as the pipeline's options; ConfigError naming the flag that is wrong.
RolloutOptions rollout_options(const RolloutCliOptions& o) {
  RolloutOptions ro;
  ro.task = o.task;
  ro.condition = o.condition;
  if (!o.dataset.empty()) {
    // The dataset's own contract: what the policy was trained on.
    if (o.fps || o.image_size)
      throw ConfigError("--fps and --image-size come from --dataset's manifest.json; drop them");
    const DatasetContract c = read_dataset_contract(o.dataset);
    ro.sample = c.sample;
    ro.mapping = c.mapping_uid;
    if (ro.condition.empty()) ro.condition = c.condition;
    if (ro.condition != c.condition)
      throw ConfigError("--condition " + ro.condition + ", but the dataset " + o.dataset +
                        " was exported for condition " + c.condition);
  } else {
    ro.sample.fps = o.fps.value_or(30.0);
    ro.sample.image_width = ro.sample.image_height = o.image_size.value_or(224);
  }
  ro.prompt = o.prompt;
  ro.episodes = o.episodes;
  ro.seed = o.seed;
  if (!o.mapping.empty() && ro.mapping.empty()) ro.mapping = o.mapping;
  ro.sim_task = rollout_task(ro);
  if (ro.sim_task && o.duration_s)
    throw ConfigError("--duration-s with --task " + o.task + ": the task sets the duration (" +
                      std::to_string(ro.sim_task->duration_s) + " s); drop --duration-s");
  ro.duration_s = o.duration_s.value_or(10.0);
  if (o.execution == "ensemble")
    ro.chunks.mode = ChunkExecution::TemporalEnsemble;
  else if (o.execution == "receding")
    ro.chunks.mode = ChunkExecution::RecedingHorizon;
  else
    throw ConfigError("--execution " + o.execution + ": ensemble or receding");
  ro.chunks.execute_steps = o.execute_steps;
  ro.chunks.ensemble_decay = o.decay;
  ro.validate();
  return ro;
}

void print_episode(const RolloutEpisode& e, int done, int total) {
  std::cerr << "[" << done << "/" << total << "] " << e.uid << "  " << rollout_end_name(e.end)
            << (e.reason.empty() ? "" : " (" + e.reason + ")") << "  " << e.policy_steps
            << " steps, " << e.inferences << " chunks, latency p50 " << e.latency_p50_ms
            << " ms p99 " << e.latency_p99_ms << " ms, held " << e.hold_s << " s"
            << (e.verdict ? "; " + task_verdict_text(*e.verdict) : std::string()) << std::endl;
}

void print_report(const GlobalOptions& global, const CliContext& ctx, const Policy& policy,
                  const RolloutOptions& ro, const RolloutReport& report) {
  if (!global.json) {
    std::printf("rollout: %zu episode(s) of %s%s", report.episodes.size(),
                policy.metadata().policy_id.c_str(), report.cancelled ? ", cancelled" : "");
    if (ro.sim_task) std::printf(", %d succeeded (detector)", report.successes);
    std::printf("\n");
    return;
  }
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& e : report.episodes) episodes.push_back(episode_json(e));
  const double n = static_cast<double>(report.episodes.size());
  std::cout << nlohmann::json{{"data", ctx.root().path().string()},
                              {"policy", policy.metadata().policy_id},
                              {"kind", policy.metadata().kind},
                              {"backbone", policy.metadata().backbone},
                              {"checkpoint_hash", policy.metadata().checkpoint_hash},
                              {"task", ro.task},
                              {"sim_task", ro.sim_task ? ro.sim_task->name : std::string()},
                              {"successes", report.successes},
                              {"success_rate", n > 0 ? report.successes / n : 0.0},
                              {"condition", ro.condition},
                              {"seed", ro.seed},
                              {"session_uid", report.session_uid},
                              {"render", report.render_mode},
                              {"cancelled", report.cancelled},
                              {"results", episodes}}
                   .dump(2)
            << std::endl;
}

int run_rollout(const GlobalOptions& global, const RolloutCliOptions& o) {
  const RolloutOptions ro = rollout_options(o);
  CliContext ctx(global);
  std::unique_ptr<Policy> policy =
      make_policy({o.policy, o.dataset, o.horizon, o.mapping}, ctx.root(), ctx.catalog(), ro.sample,
                  [](const std::string& w) { std::cerr << "rollout: " << w << std::endl; });
  const PolicyMetadata& m = policy->metadata();
  std::cerr << "rollout: " << m.kind << " policy " << m.policy_id << " ("
            << (m.backbone.empty() ? "?" : m.backbone) << ", checkpoint "
            << (m.checkpoint_hash.empty() ? "?" : m.checkpoint_hash) << ")" << std::endl;
  std::cerr << "rollout: on "
            << (ro.sim_task ? "sim task " + ro.sim_task->name : "the default robot scene")
            << std::endl;
  CancelWatch watch("rollout: interrupted, ending the rollout in progress (the hand holds)");
  const KeyboardEStop keys(STDIN_FILENO, "rollout: E-STOP from the keyboard, hand disabled");
  if (keys.state() == KeyWatch::Watching)
    std::cerr << "rollout: press e or Esc to e-stop, Ctrl-C to end the rollout" << std::endl;
  const RolloutReport report = run_sim_rollouts(ctx.store(), ctx.catalog(), *policy, ro,
                                                watch.token(), &keys.flag(), print_episode);
  print_report(global, ctx, *policy, ro, report);
  bool policy_failed = false;
  bool estopped = false;
  for (const auto& e : report.episodes) {
    policy_failed |= e.end == RolloutEnd::PolicyStopped;
    estopped |= e.end == RolloutEnd::EStopped;
  }
  if (report.cancelled) return 130;
  if (estopped) return 4;
  return policy_failed ? 3 : 0;
}

}  // namespace

void add_rollout_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<RolloutCliOptions>();
  auto* cmd = app.add_subcommand("rollout", "run a policy on the sim robot hand, recorded");
  cmd->add_option("--policy", opts->policy, "ws://HOST:PORT (openpi server), FILE.pt, replay:UID")
      ->required();
  cmd->add_option("--dataset", opts->dataset,
                  "the exported dataset: its manifest.json sets the observation, its stats.json "
                  "normalises FILE.pt");
  cmd->add_option("--task", opts->task,
                  "spray, ball or wipe: run on that sim task's scene, judged by its detector; "
                  "another catalog task is recorded only (default robot scene)");
  cmd->add_option("--condition", opts->condition, "T, P- or P+: the training data's condition");
  cmd->add_option("--mapping", opts->mapping,
                  "replay of a human demo: the catalog mapping UID that turns its encoders "
                  "into hand commands, or sim-ideal-debug (the sim's ideal inverse)");
  cmd->add_option("--prompt", opts->prompt, "task text for language-conditioned policies");
  cmd->add_option("--episodes", opts->episodes, "how many rollouts");
  cmd->add_option("--seed", opts->seed,
                  "seed of the run: with --task, episode i starts where collect --seed S put its "
                  "episode i");
  cmd->add_option("--duration-s", opts->duration_s,
                  "length of each rollout on the default scene, sim seconds (default 10; a task "
                  "sets its own)");
  cmd->add_option("--execution", opts->execution,
                  "receding (n steps a chunk) or ensemble (ACT temporal ensembling)");
  cmd->add_option("--execute-steps", opts->execute_steps, "receding: steps of each chunk");
  cmd->add_option("--decay", opts->decay, "ensemble: m in w_i = exp(-m i)");
  cmd->add_option("--horizon", opts->horizon, "replay: chunk length");
  cmd->add_option("--fps", opts->fps, "policy steps per second, without --dataset (default 30)");
  cmd->add_option("--image-size", opts->image_size,
                  "observation image side, without --dataset (default 224)");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_rollout(g, *opts); }; });
}

}  // namespace seedumi::cli
