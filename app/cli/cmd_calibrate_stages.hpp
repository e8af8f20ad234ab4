#pragma once
// seedumi calibrate babble | fit | finetune | evaluate: the calibration pipeline one stage at a
// time over recorded episodes of the catalog (app/pipelines/calibration/catalog_stages.hpp).
// Progress on stderr, Ctrl-C cancels (exit 130) without losing what was recorded.
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {

// Adds the four stages under the `calibrate` subcommand.
void add_calibrate_stage_commands(CLI::App& calibrate_subcommand, Runner& run);

}  // namespace seedumi::cli
