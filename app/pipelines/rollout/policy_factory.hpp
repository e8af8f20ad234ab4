#pragma once
// The policy behind a `--policy` value (or a campaign cell's "policy"), shared by `seedumi
// rollout`, `seedumi eval run` and the studio's Evaluation panel: ws://HOST:PORT (an openpi
// server), FILE.pt (TorchScript, normalised by the dataset's meta/stats.json) or replay:UID (a
// catalog episode's recorded actions; a human demo's hand commands through a mapping).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/export/sample_contract.hpp"
#include "core/policy/policy.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

struct PolicySpec {
  std::string policy;        // ws://HOST:PORT, FILE.pt or replay:UID
  std::string dataset;       // the exported dataset; FILE.pt needs it
  std::size_t horizon = 16;  // replay: chunk length
  // replay of a human demo: the mapping its hand commands go through, as the P-/P+ export's
  // (a catalog uid, or "sim-ideal-debug": the sim's exact inverse, for debugging only).
  std::string mapping;
};

using PolicyWarning = std::function<void(const std::string&)>;

// ConfigError for an unknown form, a FILE.pt without a dataset, an unknown episode, or a human
// demo replayed without a mapping. `warn` (may be empty) hears a server whose /healthz does not
// answer (the websocket is tried anyway).
std::unique_ptr<Policy> make_policy(const PolicySpec& spec, const DataRoot& root,
                                    const Catalog& catalog, const SampleOptions& sample,
                                    const PolicyWarning& warn = {});

}  // namespace seedumi
