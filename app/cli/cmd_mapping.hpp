#pragma once
#include <CLI/CLI.hpp>

#include "app/cli/cli_context.hpp"

namespace seedumi::cli {
void add_mapping_command(CLI::App& app, Runner& run);
}  // namespace seedumi::cli
