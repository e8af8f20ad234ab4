#pragma once
// What every subcommand needs: the data root, the catalog, and crash recovery
// run once at start (any start of either executable recovers staged episodes).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/catalog/catalog.hpp"
#include "core/recorder/recovery.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi::cli {

struct GlobalOptions {
  std::string data_dir;  // --data; empty: SEEDUMI_DATA, then XDG
  bool json = false;
};

class CliContext {
 public:
  explicit CliContext(const GlobalOptions& options);
  const DataRoot& root() const { return store_->root(); }
  EpisodeStore& store() { return *store_; }
  Catalog& catalog() { return *catalog_; }
  // Recovery outcomes of this start (empty when nothing had crashed).
  const std::vector<RecoveryOutcome>& recovered_at_start() const { return recovered_; }
  std::vector<RecoveryOutcome> recover_now();
  // An episode by uid (catalog) or by folder path.
  std::filesystem::path resolve_episode(const std::string& uid_or_path);

 private:
  std::unique_ptr<EpisodeStore> store_;
  std::unique_ptr<Catalog> catalog_;
  std::vector<RecoveryOutcome> recovered_;
};

// Subcommand registration; each returns the process exit code through `run`.
using Runner = std::function<int(const GlobalOptions&)>;
void add_record_command(CLI::App& app, Runner& run);
void add_recover_command(CLI::App& app, Runner& run);
void add_list_command(CLI::App& app, Runner& run);
void add_inspect_command(CLI::App& app, Runner& run);
void add_label_commands(CLI::App& app, Runner& run);
void add_collect_command(CLI::App& app, Runner& run);  // cmd_collect.cpp

}  // namespace seedumi::cli
