#pragma once
// seedumi-calibrate calibrate replay: paired replay of human_demo episodes on the simulated robot
// through a mapping, recorded as robot_replay episodes linked to their sources
// (app/pipelines/calibration/paired_replay_catalog.hpp). Progress on stderr, Ctrl-C cancels.
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {

// Adds `replay` under the `calibrate` subcommand.
void add_calibrate_replay_command(CLI::App& calibrate_subcommand, Runner& run);

}  // namespace seedumi::cli
