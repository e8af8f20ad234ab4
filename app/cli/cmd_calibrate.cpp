// seedumi calibrate all --rig sim --scale tiny|quick|paper [--seed N] [--save] [--json]
// The stage commands in one go over the catalog (app/pipelines/calibration/catalog_calibration):
// babbling -> f_θ0 and the polynomial baseline -> the sim operator's demos -> paired replay ->
// g_φ -> Eq. 1, then P−, P+, the polynomial and the baselines judged on the validation demos and
// scored once on the test demos (disjoint seed ranges, core/calibration seed_splits)
// (encoder-tracking RMSE: free vs contact by the human side's ground truth, hold vs moving,
// contact excess, per object) and the verdict on P+ (per object). Every babbling, demo and
// replay episode is recorded in --data's catalog.
#include "app/cli/cmd_calibrate.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/cli/cli_context.hpp"
#include "app/cli/cmd_calibrate_replay.hpp"
#include "app/cli/cmd_calibrate_stages.hpp"
#include "app/cli/cmd_calibrate_study.hpp"
#include "app/pipelines/calibration/catalog_calibration.hpp"
#include "app/pipelines/calibration/mapping_store.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"

namespace seedumi::cli {
namespace {

struct CalibrateOptions {
  std::string rig = "sim";
  std::string scale = "quick";
  std::uint64_t seed = 1;
  std::size_t history_k = 0;  // 0: the scale's default
  std::string history_memory = "off";
  std::string f_layout = "joint-local";
  std::string g_layout = "joint-local";
  std::string f_context = "pose";
  std::string g_context = "pose";
  double beta = -1.0;  // < 0: the scale's default (same below)
  double lambda = -1.0;
  double finetune_lr = -1.0;
  long finetune_epochs = -1;
  std::size_t f_epochs = 0;  // 0: the scale's default
  std::size_t g_epochs = 0;
  std::size_t refine_rounds = 0;  // 0: the scale's default
  std::size_t train_grasps = 0;
  std::size_t heldout_grasps = 0;
  std::size_t test_grasps = 0;
  int polynomial_degree = 0;  // 0: the scale's default
  std::vector<std::string> unseen_objects;
  bool save = false;
  bool activate = false;
  bool json = false;
};

CalibrationScale parse_scale(const std::string& scale) {
  if (const auto s = scale_from_name(scale)) return *s;
  throw ConfigError("--scale '" + scale + "': expected tiny, quick or paper");
}

learn::MlpLayout parse_layout(const std::string& flag, const std::string& value) {
  if (value == "joint-local") return learn::MlpLayout::JointLocal;
  if (value == "dense") return learn::MlpLayout::Dense;
  throw ConfigError(flag + " '" + value + "': expected joint-local or dense");
}

void print_row(const std::string& name, const nlohmann::json& m) {
  std::printf("%-20s %9.5f %9.5f %9.5f %9.5f %9.5f %9.5f\n", name.c_str(),
              m["free_rmse_rad"].get<double>(), m["contact_rmse_rad"].get<double>(),
              m["hold_rmse_rad"].get<double>(), m["moving_rmse_rad"].get<double>(),
              m["contact_excess_rad"].get<double>(), m["contact_max_abs_rad"].get<double>());
}

void print_split(const char* title, const nlohmann::json& mappings) {
  std::printf("%s\n%-20s %9s %9s %9s %9s %9s %9s  (RMSE, rad)\n", title, "mapping", "free",
              "contact", "hold", "moving", "excess", "cont_max");
  for (const auto& [name, m] : mappings.items()) {
    print_row(name, m);
    for (const auto& [object, o] : m["per_object"].items()) print_row("  " + object, o);
  }
}

void print_text(const nlohmann::json& j) {
  std::printf(
      "calibration on the sim rig: %llu paired episodes, %llu validation, %llu test, %.1f s\n",
      static_cast<unsigned long long>(j["paired_episodes"].get<std::uint64_t>()),
      static_cast<unsigned long long>(j["heldout_episodes"].get<std::uint64_t>()),
      static_cast<unsigned long long>(j["test_episodes"].get<std::uint64_t>()),
      j["wall_s"].get<double>());
  std::printf("exoskeleton units: human %llu, robot %llu\n",
              static_cast<unsigned long long>(j["exo_units"]["human_seed"].get<std::uint64_t>()),
              static_cast<unsigned long long>(j["exo_units"]["robot_seed"].get<std::uint64_t>()));
  std::printf("contact: %s\n", j["scoring"]["contact_source"].get<std::string>().c_str());
  print_split("validation split (the verdict's figures):", j["mappings"]);
  print_split("test split (scored once, after everything was chosen):", j["test_mappings"]);
  if (j.contains("verdict"))
    std::printf("verdict on P+: %s\n",
                j["verdict"]["passed"].get<bool>()
                    ? "passed"
                    : ("FAILED: " + j["verdict"]["why"].get<std::string>()).c_str());
}

HistoryMemory parse_memory(const std::string& value) {
  if (const auto m = history_memory_from_name(value)) return *m;
  throw ConfigError("--history-memory '" + value + "': expected off or contact-onset");
}

PoseContext parse_context(const std::string& flag, const std::string& value) {
  if (value == "pose") return PoseContext::Pose;
  if (value == "none") return PoseContext::None;
  throw ConfigError(flag + " '" + value + "': expected pose or none");
}

int run_calibrate(const GlobalOptions& global, const CalibrateOptions& o) {
  CalibrationOptions options = calibration_options(parse_scale(o.scale));
  options.seed = o.seed;
  if (o.history_k > 0) options.history_length = o.history_k;
  options.history_memory = parse_memory(o.history_memory);
  options.f_layout = parse_layout("--f-layout", o.f_layout);
  options.g_layout = parse_layout("--g-layout", o.g_layout);
  options.f_context = parse_context("--f-context", o.f_context);
  options.g_context = parse_context("--g-context", o.g_context);
  if (o.beta >= 0.0) options.finetune_beta = o.beta;
  if (o.lambda >= 0.0) options.finetune_lambda = o.lambda;
  if (o.finetune_lr > 0.0) options.finetune_learning_rate = o.finetune_lr;
  if (o.f_epochs > 0) options.f_epochs = o.f_epochs;
  if (o.g_epochs > 0) options.g_epochs = o.g_epochs;
  if (o.finetune_epochs > 0) options.finetune_epochs = static_cast<std::size_t>(o.finetune_epochs);
  if (o.refine_rounds > 0) options.refine_rounds = o.refine_rounds;
  if (o.train_grasps > 0) options.train_grasps_per_object = o.train_grasps;
  if (o.heldout_grasps > 0) options.heldout_grasps_per_object = o.heldout_grasps;
  if (o.test_grasps > 0) options.test_grasps_per_object = o.test_grasps;
  if (o.polynomial_degree != 0) options.polynomial_degree = o.polynomial_degree;
  options.unseen_objects = o.unseen_objects;  // checked by the pipeline, names listed
  // Ctrl-C sets a pending stop; the watch turns it into the cancel flag.
  CliContext ctx(global);
  CalibrationReport report;
  {
    CancelWatch watch("calibrate: interrupted, stopping after the current step");
    report = run_calibration_over_catalog(
        ctx.root(), ctx.catalog(), o.rig, options,
        [](const CalibrationProgress& p) {
          // Babbling reports every 1000 ticks; one line per simulated 10 s is plenty.
          if (p.stage == CalibrationStage::Babbling && (p.sample || p.done % 10000 != 0)) return;
          std::cerr << describe(p) << "\n";
        },
        watch.token());
  }
  nlohmann::json j = to_json(report);
  if (!report.cancelled) {
    const MappingVerdict v = judge_report(report);
    j["verdict"] = {{"passed", v.passed()}, {"why", v.why}, {"failed_objects", v.failed_objects}};
  }
  int exit_code = report.cancelled ? 130 : 0;
  if (!report.cancelled && (o.save || o.activate)) {
    const MappingRecord m = store_calibration(ctx.root(), ctx.catalog(), o.rig, report,
                                              parse_scale(o.scale), MappingOrigin::CalibrateAll)
                                .record;
    j["saved"] = {{"uid", m.uid},
                  {"folder", (ctx.root().path() / m.relative_path).string()},
                  {"validation", m.validation == MappingValidation::Passed ? "passed" : "failed"}};
    std::cerr << "calibrate: saved " << m.uid << " to "
              << (ctx.root().path() / m.relative_path).string() << "\n";
    if (m.validation == MappingValidation::Failed) {
      std::cerr << "calibrate: " << m.uid << " failed validation (" << m.notes
                << "); it is stored as rejected and was not activated\n";
      if (o.activate) exit_code = 4;
    } else if (o.activate) {
      ctx.catalog().activate_mapping(m.uid);
      j["saved"]["active"] = true;
      std::cerr << "calibrate: " << m.uid << " is now the active mapping of rig '" << o.rig
                << "'\n";
    }
  }
  if (global.json || o.json) {
    std::cout << j.dump(2) << std::endl;
  } else if (!report.cancelled) {
    print_text(j);
  }
  return exit_code;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<CalibrateOptions>();
  auto* cmd = app.add_subcommand("calibrate", "encoder-to-command mapping calibration");
  cmd->require_subcommand(1);
  add_calibrate_replay_command(*cmd, run);
  add_calibrate_stage_commands(*cmd, run);
  add_calibrate_study_command(*cmd, run);
  auto* all = cmd->add_subcommand(
      "all",
      "babbling, f0, paired replay, forward model, Eq. 1; P-/P+/polynomial and baselines on "
      "held-out grasps, per-object verdict");
  all->add_option("--rig", opts->rig, "which rig (sim)");
  all->add_option("--scale", opts->scale, "tiny (test), quick (minutes) or paper (250 episodes)");
  all->add_option("--seed", opts->seed, "seed of babbling, grasps and training");
  all->add_option("--history-k", opts->history_k, "K previous encoder readings in f's input");
  all->add_option("--history-memory", opts->history_memory,
                  "longer-memory features in f's and g's input: off (default, M.1's history) or "
                  "contact-onset (travel and time since the closing began, 100 ms difference)");
  all->add_option("--f-layout", opts->f_layout, "f's network: joint-local (default) or dense");
  all->add_option("--g-layout", opts->g_layout, "g's network: joint-local (default) or dense");
  all->add_option(
      "--f-context", opts->f_context,
      "f sees the whole-hand pose (pose, default; learned in fine-tuning) or not (none)");
  all->add_option("--g-context", opts->g_context,
                  "g sees the whole-hand command pose (pose, default) or not (none)");
  all->add_option("--beta", opts->beta, "Eq. 1 beta (pull toward the replayed commands)");
  all->add_option("--lambda", opts->lambda, "Eq. 1 lambda (command smoothness)");
  all->add_option("--finetune-lr", opts->finetune_lr, "fine-tuning learning rate");
  all->add_option("--finetune-epochs", opts->finetune_epochs, "fine-tuning epochs");
  all->add_option("--f-epochs", opts->f_epochs, "epochs of f_θ0 on babbling");
  all->add_option("--g-epochs", opts->g_epochs, "epochs of g_φ per round");
  all->add_option("--refine-rounds", opts->refine_rounds,
                  "replay-and-refine rounds of M.2 (2 = one more round)");
  all->add_option("--train-grasps", opts->train_grasps, "paired training grasps per object");
  all->add_option("--heldout-grasps", opts->heldout_grasps,
                  "validation grasps per object (the verdict and the rounds are judged on them)");
  all->add_option("--test-grasps", opts->test_grasps,
                  "test grasps per object (scored once, at the end)");
  all->add_option("--polynomial-degree", opts->polynomial_degree,
                  "degree of the per-joint polynomial baseline (1..12; default 3)");
  all->add_option("--unseen-object", opts->unseen_objects,
                  "leave this object out of paired training and only evaluate on it (repeatable)");
  all->add_flag("--save", opts->save,
                "write P+ to <data>/mappings/<uid>/ and register it in the catalog");
  all->add_flag("--activate", opts->activate,
                "--save, then make it the rig's active mapping if it passes validation");
  all->add_flag("--json", opts->json, "machine-readable output");
  all->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_calibrate(g, *opts); }; });
}

}  // namespace seedumi::cli
