// seedumi rollout: runs a policy on the sim robot hand, each run a `rollout`
// episode (app/pipelines/rollout). Ctrl-C ends the rollout in progress safely:
// the hand holds, the episode is closed and filed with why it ended.
//   seedumi rollout --policy ws://HOST:PORT | FILE.pt | replay:UID
//                   [--dataset DIR] [--task T] [--condition T|P-|P+] [--episodes N]
//                   [--seed S] [--duration-s S] [--execution ensemble|receding]
//                   [--execute-steps N] [--decay M] [--horizon H] [--prompt TEXT] [--json]
#include "app/cli/cmd_rollout.hpp"

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/policy_factory.hpp"
#include "app/pipelines/rollout/dataset_contract.hpp"
#include "app/pipelines/rollout/sim_rollout.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

struct RolloutCliOptions {
  std::string policy;
  std::string dataset;
  std::string task;
  std::string condition;
  std::string prompt;
  int episodes = 1;
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  std::string execution = "receding";
  std::size_t execute_steps = 8;
  double decay = 0.01;
  std::size_t horizon = 16;
  std::optional<double> fps;
  std::optional<int> image_size;
};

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
          {"dropped", e.dropped}};
}

int run_rollout(const GlobalOptions& global, const RolloutCliOptions& o) {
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
  ro.duration_s = o.duration_s;
  if (o.execution == "ensemble")
    ro.chunks.mode = ChunkExecution::TemporalEnsemble;
  else if (o.execution == "receding")
    ro.chunks.mode = ChunkExecution::RecedingHorizon;
  else
    throw ConfigError("--execution " + o.execution + ": ensemble or receding");
  ro.chunks.execute_steps = o.execute_steps;
  ro.chunks.ensemble_decay = o.decay;
  ro.validate();

  CliContext ctx(global);
  std::unique_ptr<Policy> policy = make_policy({o.policy, o.dataset, o.horizon}, ctx, ro.sample);
  std::cerr << "rollout: " << policy->metadata().kind << " policy " << policy->metadata().policy_id
            << " (" << (policy->metadata().backbone.empty() ? "?" : policy->metadata().backbone)
            << ", checkpoint "
            << (policy->metadata().checkpoint_hash.empty() ? "?"
                                                           : policy->metadata().checkpoint_hash)
            << ")" << std::endl;
  CancelWatch watch("rollout: interrupted, ending the rollout in progress (the hand holds)");
  const RolloutReport report = run_sim_rollouts(
      ctx.store(), ctx.catalog(), *policy, ro, watch.token(), nullptr,
      [](const RolloutEpisode& e, int done, int total) {
        std::cerr << "[" << done << "/" << total << "] " << e.uid << "  " << rollout_end_name(e.end)
                  << (e.reason.empty() ? "" : " (" + e.reason + ")") << "  " << e.policy_steps
                  << " steps, " << e.inferences << " chunks, latency p50 " << e.latency_p50_ms
                  << " ms p99 " << e.latency_p99_ms << " ms, held " << e.hold_s << " s"
                  << std::endl;
      });
  bool policy_failed = false;
  for (const auto& e : report.episodes) policy_failed |= e.end == RolloutEnd::PolicyStopped;
  if (global.json) {
    nlohmann::json episodes = nlohmann::json::array();
    for (const auto& e : report.episodes) episodes.push_back(episode_json(e));
    std::cout << nlohmann::json{{"data", ctx.root().path().string()},
                                {"policy", policy->metadata().policy_id},
                                {"kind", policy->metadata().kind},
                                {"backbone", policy->metadata().backbone},
                                {"checkpoint_hash", policy->metadata().checkpoint_hash},
                                {"task", o.task},
                                {"condition", o.condition},
                                {"seed", o.seed},
                                {"session_uid", report.session_uid},
                                {"render", report.render_mode},
                                {"cancelled", report.cancelled},
                                {"results", episodes}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("rollout: %zu episode(s) of %s%s\n", report.episodes.size(),
                policy->metadata().policy_id.c_str(), report.cancelled ? ", cancelled" : "");
  }
  if (report.cancelled) return 130;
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
  cmd->add_option("--task", opts->task, "catalog task the rollout is for (recorded)");
  cmd->add_option("--condition", opts->condition, "T, P- or P+: the training data's condition");
  cmd->add_option("--prompt", opts->prompt, "task text for language-conditioned policies");
  cmd->add_option("--episodes", opts->episodes, "how many rollouts");
  cmd->add_option("--seed", opts->seed, "seed of the run (recorded)");
  cmd->add_option("--duration-s", opts->duration_s, "length of each rollout, sim seconds");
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
