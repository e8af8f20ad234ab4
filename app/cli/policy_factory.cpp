#include "app/cli/policy_factory.hpp"

#include <chrono>
#include <iostream>

#include "core/errors.hpp"
#include "core/learn/torchscript_policy.hpp"
#include "core/policy/replay_policy.hpp"
#include "drivers/policy/openpi_policy.hpp"

namespace seedumi::cli {

std::unique_ptr<Policy> make_policy(const PolicySpec& spec, CliContext& ctx,
                                    const SampleOptions& sample) {
  const std::string& p = spec.policy;
  if (p.rfind("ws://", 0) == 0) {
    OpenpiConfig c;
    c.uri = p;
    if (!openpi_healthy(p, std::chrono::milliseconds(2000)))
      std::cerr << "rollout: " << p << "/healthz did not answer OK; trying the websocket anyway"
                << std::endl;
    return std::make_unique<OpenpiPolicy>(c);
  }
  if (p.rfind("replay:", 0) == 0) {
    const std::string uid = p.substr(7);
    const std::filesystem::path folder = ctx.resolve_episode(uid);
    SamplerConfig c;
    c.sample = sample;
    const auto row = ctx.catalog().get_episode(uid);
    c.state_source =
        row && row->kind == EpisodeKind::HumanDemo ? EncoderSide::Human : EncoderSide::Robot;
    return std::make_unique<ReplayPolicy>(folder, c, spec.horizon);
  }
  if (p.size() > 3 && p.substr(p.size() - 3) == ".pt") {
    if (spec.dataset.empty())
      throw ConfigError("--policy " + p +
                        ": a TorchScript policy needs --dataset DIR (its meta/stats.json "
                        "normalises the state and the actions)");
    return std::make_unique<TorchScriptPolicy>(
        p, read_lerobot_stats(std::filesystem::path(spec.dataset) / "meta" / "stats.json"));
  }
  throw ConfigError("--policy '" + p + "': expected ws://HOST:PORT, FILE.pt or replay:UID");
}

}  // namespace seedumi::cli
