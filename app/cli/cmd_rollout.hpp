#pragma once
#include "app/cli/cli_context.hpp"

namespace seedumi::cli {
// seedumi rollout --policy ws://HOST:PORT|FILE.pt|replay:UID [--task T] [--episodes N]
// [--seed S] [--json]: policy rollouts on the sim robot hand (docs/POLICY.md).
void add_rollout_command(CLI::App& app, Runner& run);
}  // namespace seedumi::cli
