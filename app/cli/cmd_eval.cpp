// seedumi eval: evaluation campaigns (docs/EVALUATION.md).
//   seedumi eval run CAMPAIGN.json [--catalog DIR]     runs what is missing (resumes)
//   seedumi eval run CAMPAIGN.json --rig RIG           the same on a live rig, paced by the
//                                                       operator's keys (operator_keys.hpp)
//   seedumi eval status [NAME] [--catalog DIR] [--json] done/total and successes per cell
//   seedumi eval report NAME --out DIR                  report.md, report.csv, report.png
//   seedumi eval efficiency [--campaign NAME] [--task T] --out DIR
//                                                       efficiency.md, .csv, .png
// --catalog DIR is the data folder holding catalog.sqlite (as the global --data).
#include "app/cli/cmd_eval.hpp"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <unistd.h>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/key_estop.hpp"
#include "app/cli/operator_keys.hpp"
#include "app/pipelines/eval/eval_charts.hpp"
#include "app/pipelines/eval/eval_run.hpp"
#include "app/pipelines/eval/operator_run.hpp"
#include "core/errors.hpp"
#include "core/eval/efficiency.hpp"
#include "core/eval/eval_report.hpp"
#include "drivers/registry/all_drivers.hpp"
#include "drivers/registry/external_drive.hpp"
#include "drivers/registry/live_rig.hpp"
#include "drivers/rig/rig_factory.hpp"

namespace seedumi::cli {
namespace {

namespace fs = std::filesystem;

struct EvalCliOptions {
  std::string campaign_file;
  std::string name;
  std::string catalog_dir;
  std::string out_dir;
  std::string task;
  std::string rig;  // set: operator-paced on this live rig
  bool json = false;
};

GlobalOptions with_catalog(const GlobalOptions& g, const EvalCliOptions& o) {
  GlobalOptions out = g;
  if (!o.catalog_dir.empty()) out.data_dir = o.catalog_dir;
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError("cannot read campaign file " + file.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path out_folder(const std::string& dir) {
  if (dir.empty()) throw ConfigError("--out DIR is required");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw IoError("cannot create the output folder " + dir);
  return dir;
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw IoError("cannot write " + file.string());
}

void print_event(const EvalRunEvent& e) {
  const std::string cell = cell_label(*e.cell);
  if (!e.episode) {
    std::cerr << "eval: " << cell << ": " << e.cell_done << "/" << e.cell_planned
              << " done, policy " << e.cell->policy << std::endl;
    return;
  }
  std::cerr << "[" << e.done << "/" << e.planned << "] " << cell << " " << e.cell_done << "/"
            << e.cell_planned << "  " << e.episode->uid << "  " << rollout_end_name(e.episode->end)
            << (e.episode->reason.empty() ? "" : " (" + e.episode->reason + ")") << std::endl;
  const RolloutEpisode& r = *e.episode;
  if (r.commands_sent == 0 || r.sim_duration_s <= 0) return;  // the lockstep sim's have none
  std::fprintf(stderr,
               "  live: %.2f s, %llu hand commands (%.0f Hz), %llu late ticks, held %.3f s, "
               "%zu inferences p50 %.2f ms p99 %.2f ms, %llu frames\n",
               r.sim_duration_s, static_cast<unsigned long long>(r.commands_sent),
               static_cast<double>(r.commands_sent) / r.sim_duration_s,
               static_cast<unsigned long long>(r.late_ticks), r.hold_s, r.inferences,
               r.latency_p50_ms, r.latency_p99_ms, static_cast<unsigned long long>(r.frames));
}

// Operator mode: the campaign on a live rig (the sim's robot driven externally, as `seedumi
// teleop` does), rollout by rollout through the terminal's prompts.
EvalRunResult run_on_rig(CliContext& ctx, const Campaign& campaign, const std::string& rig_arg,
                         const EvalPolicyFactory& factory, const CancelWatch& watch) {
  if (::isatty(STDIN_FILENO) != 1)
    throw ConfigError(
        "eval run --rig: the operator answers on the terminal (Enter, s, f, q, e): "
        "stdin is not one");
  RigConfig config = rig_config_for(rig_arg);
  drive_robot_externally(config);
  StreamHub hub;
  RolloutTap tap(&hub);
  LiveRig live(std::move(config), tap, CameraUse::On);
  Rig* rig = live.rig();
  if (!rig || !rig->hand() || !rig->arm() || !live.has_camera())
    throw ConfigError("eval run --rig: rig '" + live.name() +
                      "' needs a robot hand, a robot arm and a camera for policy rollouts");
  RecorderOptions ropts;
  ropts.video = VideoMode::Record;
  RecordingController recording(ctx.store(), ctx.catalog(), hub, ropts, "eval " + campaign.name,
                                live.name());
  TerminalGate gate(watch.token());
  KeyboardEStop keys(STDIN_FILENO, "E-STOP from the keyboard: hand disabled",
                     [&gate](char c) { gate.on_key(c); });
  gate.set_estop(&keys.flag());
  live.start();
  LiveRolloutRig lr{*rig->hand(), rig->arm().get(), tap, recording, ctx.catalog(), live.name()};
  const LiveRolloutControl control{watch.token(), &gate.flags().pause(), &gate.flags().stop(),
                                   &keys.flag()};
  const EvalRunResult r =
      run_operator_campaign(ctx.catalog(), campaign, factory, lr, gate, control, print_event);
  live.stop();
  return r;
}

int exit_code(EvalRunEnd end) {
  switch (end) {
    case EvalRunEnd::Complete:
    case EvalRunEnd::Paused:
      return 0;
    case EvalRunEnd::Cancelled:
      return 130;
    case EvalRunEnd::CellStopped:
      return 3;
    case EvalRunEnd::EStopped:
      return 4;
  }
  return 1;
}

int run_eval(const GlobalOptions& global, const EvalCliOptions& o) {
  const fs::path file = fs::absolute(o.campaign_file);
  const Campaign campaign = parse_campaign(read_text(file), file.string(), file.parent_path());
  CliContext ctx(with_catalog(global, o));
  CancelWatch watch("eval: interrupted, ending the rollout in progress (run again to resume)");
  const EvalPolicyFactory factory =
      catalog_policy_factory(ctx.root(), ctx.catalog(), campaign,
                             [](const std::string& w) { std::cerr << "eval: " << w << std::endl; });
  const EvalRunResult r = o.rig.empty() ? run_campaign(ctx.store(), ctx.catalog(), campaign,
                                                       factory, watch.token(), print_event)
                                        : run_on_rig(ctx, campaign, o.rig, factory, watch);
  const std::string end(eval_run_end_name(r.end));
  if (global.json) {
    std::cout << nlohmann::json{{"campaign", campaign.name},
                                {"rig", o.rig.empty() ? "sim (lockstep)" : o.rig},
                                {"end", end},
                                {"reason", r.reason},
                                {"filed", r.filed},
                                {"done", r.done},
                                {"planned", r.planned}}
                     .dump(2)
              << std::endl;
  } else {
    std::printf("eval %s: %s, %d of %d rollouts done (%d filed by this run)%s%s\n",
                campaign.name.c_str(), end.c_str(), r.done, r.planned, r.filed,
                r.reason.empty() ? "" : ": ", r.reason.c_str());
  }
  return exit_code(r.end);
}

nlohmann::json opt_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json status_json(const EvalReport& r) {
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : r.cells)
    cells.push_back({{"task", c.task},
                     {"backbone", c.backbone},
                     {"condition", std::string(export_condition_name(c.condition))},
                     {"planned", c.planned},
                     {"done", c.done},
                     {"successes", c.successes},
                     {"failures", c.failures},
                     {"unlabelled", c.unlabelled},
                     {"rate", opt_json(c.rate)},
                     {"wilson", {c.interval.low, c.interval.high}}});
  nlohmann::json rollouts = nlohmann::json::array();
  for (const auto& d : r.rollouts)
    rollouts.push_back({{"task", d.task},
                        {"backbone", d.backbone},
                        {"condition", std::string(export_condition_name(d.condition))},
                        {"episode", d.outcome.episode_uid},
                        {"end", d.outcome.end},
                        {"counts", d.outcome.counts},
                        {"success", d.outcome.success ? nlohmann::json(*d.outcome.success)
                                                      : nlohmann::json(nullptr)}});
  return {{"campaign", r.campaign},
          {"planned", r.planned},
          {"done", r.done},
          {"cells", cells},
          {"rollouts", rollouts}};
}

int run_status(const GlobalOptions& global, const EvalCliOptions& o) {
  CliContext ctx(with_catalog(global, o));
  const bool json = global.json || o.json;
  if (o.name.empty()) {  // every campaign, one line each
    nlohmann::json all = nlohmann::json::array();
    for (const auto& c : ctx.catalog().campaigns()) {
      const CampaignState s = load_campaign_state(ctx.catalog(), c.name);
      all.push_back({{"campaign", c.name}, {"done", s.counted()}, {"planned", s.planned()}});
      if (!json) std::printf("%s  %d/%d\n", c.name.c_str(), s.counted(), s.planned());
    }
    if (json) std::cout << all.dump(2) << std::endl;
    return 0;
  }
  const EvalReport r = build_report(load_campaign_state(ctx.catalog(), o.name));
  if (json) {
    std::cout << status_json(r).dump(2) << std::endl;
    return 0;
  }
  std::printf("campaign %s: %d of %d rollouts done\n", r.campaign.c_str(), r.done, r.planned);
  std::printf("%-24s %-10s %-4s %9s %4s %4s %4s  %s\n", "task", "backbone", "cond", "done", "S",
              "F", "U", "rate [wilson 95%]");
  for (const auto& c : r.cells) {
    const std::string done = std::to_string(c.done) + "/" + std::to_string(c.planned);
    std::printf("%-24s %-10s %-4s %9s %4d %4d %4d  %s\n", c.task.c_str(), c.backbone.c_str(),
                std::string(export_condition_name(c.condition)).c_str(), done.c_str(), c.successes,
                c.failures, c.unlabelled, format_rate(c.rate, c.interval).c_str());
  }
  return 0;
}

int run_report(const GlobalOptions& global, const EvalCliOptions& o) {
  CliContext ctx(with_catalog(global, o));
  const EvalReport r = build_report(load_campaign_state(ctx.catalog(), o.name));
  const fs::path out = out_folder(o.out_dir);
  write_file(out / "report.md", report_markdown(r));
  write_file(out / "report.csv", report_csv(r));
  write_report_png(r, out / "report.png");
  std::printf("eval report %s: %d of %d rollouts done -> %s/report.{md,csv,png}\n",
              r.campaign.c_str(), r.done, r.planned, out.string().c_str());
  return 0;
}

int run_efficiency(const GlobalOptions& global, const EvalCliOptions& o) {
  CliContext ctx(with_catalog(global, o));
  std::optional<PolicySuccess> policy;
  if (!o.name.empty()) {
    const EvalReport r = build_report(load_campaign_state(ctx.catalog(), o.name));
    policy = PolicySuccess{r.campaign, r.condition_mean(ExportCondition::PPlus),
                           r.condition_mean(ExportCondition::T)};
  }
  const EfficiencyReport e = compute_efficiency(ctx.catalog().list_episodes(), o.task, policy);
  const fs::path out = out_folder(o.out_dir);
  write_file(out / "efficiency.md", efficiency_markdown(e));
  write_file(out / "efficiency.csv", efficiency_csv(e));
  write_efficiency_png(e, out / "efficiency.png");
  std::printf("eval efficiency: raw %s, success-normalised %s -> %s/efficiency.{md,csv,png}\n",
              e.raw_ratio ? std::to_string(*e.raw_ratio).c_str() : "-",
              e.normalised_ratio ? std::to_string(*e.normalised_ratio).c_str() : "-",
              out.string().c_str());
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<EvalCliOptions>();
  auto* eval = app.add_subcommand("eval", "evaluation campaigns and the efficiency report");
  eval->require_subcommand(1);
  auto catalog = [opts](CLI::App* cmd) {
    cmd->add_option("--catalog", opts->catalog_dir,
                    "data folder with catalog.sqlite (default: the global --data)");
  };
  auto* r = eval->add_subcommand("run", "run a campaign's missing rollouts (resumes)");
  r->add_option("campaign", opts->campaign_file, "CAMPAIGN.json")->required();
  r->add_option("--rig", opts->rig,
                "run on this live rig (sim, a rig file), paced by the operator on the terminal");
  catalog(r);
  r->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_eval(g, *opts); }; });

  auto* s = eval->add_subcommand("status", "done/total and successes per cell");
  s->add_option("name", opts->name, "campaign name (none: list the campaigns)");
  s->add_flag("--json", opts->json, "machine-readable output");
  catalog(s);
  s->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_status(g, *opts); }; });

  auto* rep = eval->add_subcommand("report", "report.md, report.csv and report.png");
  rep->add_option("name", opts->name, "campaign name")->required();
  rep->add_option("--out", opts->out_dir, "output folder")->required();
  catalog(rep);
  rep->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_report(g, *opts); }; });

  auto* eff = eval->add_subcommand("efficiency", "successful demos per 30 min, SEED-UMI vs T");
  eff->add_option("--campaign", opts->name, "normalise by this campaign's P+ / T rollout success");
  eff->add_option("--task", opts->task, "only this task's demos");
  eff->add_option("--out", opts->out_dir, "output folder")->required();
  catalog(eff);
  eff->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_efficiency(g, *opts); }; });
}

}  // namespace seedumi::cli
