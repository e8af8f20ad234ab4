#pragma once
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {
// seedumi export ... (a dataset from catalog episodes) and seedumi exports (what was exported).
void add_export_commands(CLI::App& app, Runner& run);
}  // namespace seedumi::cli
