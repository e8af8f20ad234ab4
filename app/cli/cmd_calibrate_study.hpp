#pragma once
// seedumi calibrate study leave-one-out|unseen|labour --scale tiny|quick [--objects a,b]
//   [--demos 5,10,25] --seed S --out DIR
// The generalisation studies (app/pipelines/calibration/calibration_study.hpp): whole
// calibration runs, each with its own seeds and exoskeleton units, scored on their test split;
// the table (study.md / .csv / .json) and the plot (study.png) in DIR, rewritten after every
// run. Progress on stderr; Ctrl-C stops after the current step and keeps the finished runs.
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {

// Adds `study` under the `calibrate` subcommand.
void add_calibrate_study_command(CLI::App& calibrate_subcommand, Runner& run);

}  // namespace seedumi::cli
