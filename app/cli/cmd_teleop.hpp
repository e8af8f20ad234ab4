#pragma once
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {
// seedumi teleop --mapping UID --duration-s S [--record]: teleoperation (condition T) on the rig
// through a learned mapping, with its latency and guard events (docs/TELEOP.md).
void add_teleop_command(CLI::App& app, Runner& run);
}  // namespace seedumi::cli
