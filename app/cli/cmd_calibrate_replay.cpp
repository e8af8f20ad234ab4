// seedumi-calibrate --data DIR calibrate replay [--mapping FOLDER | --polynomial FILE]
//                   [--rig sim] [--history-k K] [--json] EPISODE...
// Without a mapping option: the rig's active mapping in the catalog, else the newest artifact
// under <data>/mappings/. Prints the new replay uids (one per line), or JSON.
#include "app/cli/cmd_calibrate_replay.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

struct ReplayCliOptions {
  std::string mapping_folder;
  std::string polynomial_file;
  std::string rig = "sim";
  std::size_t history_k = kDefaultReplayHistoryK;
  std::vector<std::string> episodes;
  bool json = false;
};

const char* end_name(ReplayEnd end) {
  switch (end) {
    case ReplayEnd::Complete:
      return "complete";
    case ReplayEnd::Cancelled:
      return "cancelled";
    case ReplayEnd::Failed:
      return "failed";
  }
  return "?";
}

nlohmann::json to_json(const PairedReplayBatch& b, const ReplayMapping& mapping) {
  nlohmann::json replays = nlohmann::json::array();
  for (const ReplayedEpisode& r : b.replays) {
    replays.push_back({{"human_uid", r.human_uid},
                       {"replay_uid", r.replay_uid},
                       {"end", end_name(r.end)},
                       {"status", std::string(episode_status_name(r.status))},
                       {"in_bin", r.end != ReplayEnd::Complete},
                       {"folder", r.folder.string()},
                       {"ticks", r.ticks},
                       {"human_samples", r.human_samples},
                       {"duration_s", r.duration_s},
                       {"guard", format_guard_status(r.guard)},
                       {"note", r.note}});
  }
  return {{"session_uid", b.session_uid},
          {"mapping_uid", mapping.uid()},
          {"mapping_path", mapping.source().path.string()},
          {"replays", replays},
          {"replay_uids", b.complete_replay_uids()},
          {"cancelled", b.cancelled},
          {"error", b.error}};
}

int run_replay(const GlobalOptions& global, const ReplayCliOptions& o) {
  if (!o.mapping_folder.empty() && !o.polynomial_file.empty())
    throw ConfigError("give --mapping FOLDER or --polynomial FILE, not both");
  CliContext ctx(global);
  std::optional<ReplayMappingSource> given;
  if (!o.mapping_folder.empty()) {
    // A catalog uid works as well as a folder (the stages print uids).
    std::filesystem::path folder = o.mapping_folder;
    if (!std::filesystem::exists(folder))
      if (const auto m = ctx.catalog().get_mapping(o.mapping_folder))
        folder = ctx.root().path() / m->relative_path;
    given = {ReplayMappingKind::Learned, folder};
  }
  if (!o.polynomial_file.empty()) given = {ReplayMappingKind::Polynomial, o.polynomial_file};
  const std::optional<ReplayMappingSource> source =
      find_replay_mapping(ctx.root(), ctx.catalog(), o.rig, given);
  if (!source)
    throw ConfigError("no mapping: rig '" + o.rig + "' has no active mapping in " +
                      ctx.catalog().path().string() + " and " +
                      (ctx.root().path() / "mappings").string() +
                      " holds no artifact; pass --mapping FOLDER or --polynomial FILE");
  ReplayMapping mapping = ReplayMapping::load(*source, o.history_k);
  check_replay_sources(ctx.catalog(), o.episodes);  // refuse before the robot starts

  // Ctrl-C then only sets a pending stop the watch turns into the cancel flag.
  CancelWatch watch("calibrate replay: interrupted, stopping after the current tick");
  PairedReplayOptions options;
  options.rig = o.rig;
  options.history_length_k = o.history_k;
  options.cancel = watch.token();
  options.progress_every_ticks = 1000;
  options.progress = [](const PairedReplayProgress& p) {
    if (!p.replay_uid.empty()) {
      std::cerr << "[replay] " << p.episodes_done << "/" << p.episodes_total
                << " done: " << p.replay_uid << "\n";
    } else if (!p.human_uid.empty()) {
      std::cerr << "[replay] " << p.human_uid << " " << static_cast<int>(p.fraction * 100.0)
                << " % of the batch\n";
    }
  };
  const PairedReplayBatch batch =
      replay_human_episodes(ctx.root(), ctx.catalog(), o.episodes, mapping, options);

  if (global.json || o.json) {
    std::cout << to_json(batch, mapping).dump(2) << std::endl;
  } else {
    for (const std::string& uid : batch.complete_replay_uids()) std::cout << uid << "\n";
    std::cout.flush();
  }
  for (const ReplayedEpisode& r : batch.replays)
    if (!r.note.empty())
      std::cerr << "calibrate replay: " << r.replay_uid << ": " << r.note << " (in the bin)\n";
  if (!batch.error.empty()) {
    std::cerr << "seedumi-calibrate: error: " << batch.error << "\n";
    return 2;
  }
  return batch.cancelled ? 130 : 0;
}

}  // namespace

void add_calibrate_replay_command(CLI::App& calibrate, Runner& run) {
  auto opts = std::make_shared<ReplayCliOptions>();
  auto* cmd = calibrate.add_subcommand(
      "replay",
      "replay human episodes on the robot through a mapping; record linked robot_replay episodes");
  cmd->add_option("--mapping", opts->mapping_folder,
                  "mapping artifact folder (model.pt + metadata.json) or catalog uid; default: the "
                  "rig's active mapping, else the newest under <data>/mappings/");
  cmd->add_option("--polynomial", opts->polynomial_file,
                  "replay through the polynomial baseline (its JSON file) instead");
  cmd->add_option("--rig", opts->rig, "which robot (sim)");
  cmd->add_option("--history-k", opts->history_k,
                  "K of the rig's history features; a mapping built for another K is refused");
  cmd->add_flag("--json", opts->json, "machine-readable output");
  cmd->add_option("episodes", opts->episodes, "human_demo episode uids")->required();
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_replay(g, *opts); }; });
}

}  // namespace seedumi::cli
