#include "app/pipelines/rollout/policy_factory.hpp"

#include <chrono>

#include "app/pipelines/rollout/replay_commands.hpp"
#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/errors.hpp"
#include "core/learn/torchscript_policy.hpp"
#include "core/policy/replay_policy.hpp"
#include "drivers/policy/openpi_policy.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {
namespace {

std::unique_ptr<Policy> replay_policy(const PolicySpec& spec, const DataRoot& root,
                                      const Catalog& catalog, const SampleOptions& sample) {
  const std::string uid = spec.policy.substr(7);
  const auto row = catalog.get_episode(uid);
  if (!row) throw ConfigError("replay:" + uid + ": no such episode in " + catalog.path().string());
  if (row->relative_path.empty())
    throw ConfigError("replay:" + uid + ": the episode has no files (status " +
                      std::string(episode_status_name(row->status)) + ")");
  const std::filesystem::path folder = root.path() / row->relative_path;
  // A human demo has no robot commands: its hand actions go through a mapping, built the way
  // the P-/P+ export builds them. The mapper is only needed while the replay reads the episode.
  std::unique_ptr<TeleopMapper> mapper;
  if (row->kind == EpisodeKind::HumanDemo && spec.mapping == "sim-ideal-debug")
    mapper = sim_ideal_debug_mapper(kDefaultRobotExoSeed);
  else if (row->kind == EpisodeKind::HumanDemo && !spec.mapping.empty())
    mapper = load_learned_teleop_mapper(root, catalog, spec.mapping);
  return std::make_unique<ReplayPolicy>(
      folder, replay_sampler_config(folder, row->kind, sample, mapper.get()), spec.horizon);
}

}  // namespace

std::unique_ptr<Policy> make_policy(const PolicySpec& spec, const DataRoot& root,
                                    const Catalog& catalog, const SampleOptions& sample,
                                    const PolicyWarning& warn) {
  const std::string& p = spec.policy;
  if (p.rfind("ws://", 0) == 0) {
    OpenpiConfig c;
    c.uri = p;
    if (!openpi_healthy(p, std::chrono::milliseconds(2000)) && warn)
      warn(p + "/healthz did not answer OK; trying the websocket anyway");
    return std::make_unique<OpenpiPolicy>(c);
  }
  if (p.rfind("replay:", 0) == 0) return replay_policy(spec, root, catalog, sample);
  if (p.size() > 3 && p.substr(p.size() - 3) == ".pt") {
    if (spec.dataset.empty())
      throw ConfigError("policy " + p +
                        ": a TorchScript policy needs its dataset (--dataset DIR, or a campaign "
                        "cell's \"dataset\"): its meta/stats.json normalises the state and the "
                        "actions");
    return std::make_unique<TorchScriptPolicy>(
        p, read_lerobot_stats(std::filesystem::path(spec.dataset) / "meta" / "stats.json"));
  }
  throw ConfigError("policy '" + p + "': expected ws://HOST:PORT, FILE.pt or replay:UID");
}

}  // namespace seedumi
