#pragma once
#include "app/cli/cli_context.hpp"

namespace seedumi::cli {

// seedumi eval run CAMPAIGN.json | status [NAME] | report NAME --out DIR |
// efficiency [--campaign NAME] --out DIR: evaluation campaigns over policy
// rollouts and the collection-efficiency report (docs/EVALUATION.md).
void add_eval_command(CLI::App& app, Runner& run);

}  // namespace seedumi::cli
