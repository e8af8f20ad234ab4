#pragma once
// The policy behind a `--policy` value, shared by `seedumi rollout` and
// `seedumi eval run`: ws://HOST:PORT (an openpi server), FILE.pt (TorchScript,
// normalised by the dataset's meta/stats.json) or replay:UID (a catalog
// episode's recorded actions).
#include <cstddef>
#include <memory>
#include <string>

#include "app/cli/cli_context.hpp"
#include "core/export/sample_contract.hpp"
#include "core/policy/policy.hpp"

namespace seedumi::cli {

struct PolicySpec {
  std::string policy;        // the --policy value
  std::string dataset;       // the exported dataset; FILE.pt needs it
  std::size_t horizon = 16;  // replay: chunk length
};

// ConfigError for an unknown form or a FILE.pt without a dataset.
std::unique_ptr<Policy> make_policy(const PolicySpec& spec, CliContext& ctx,
                                    const SampleOptions& sample);

}  // namespace seedumi::cli
