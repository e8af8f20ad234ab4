// seedumi calibrate all --rig sim --scale quick|paper [--seed N] [--json]
// Babbling -> f_θ0 and the polynomial baseline -> paired replay -> g_φ -> Eq. 1, then P−, P+ and
// the polynomial judged on held-out grasps (encoder-tracking RMSE, free vs contact).
#include "app/cli/cmd_calibrate.hpp"

#include <atomic>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/cli/stop_signals.hpp"
#include "core/errors.hpp"
#include "drivers/calibration/calibration_pipeline.hpp"

namespace seedumi::cli {
namespace {

struct CalibrateOptions {
  std::string rig = "sim";
  std::string scale = "quick";
  std::uint64_t seed = 1;
  std::size_t history_k = 0;  // 0: the scale's default
  std::string f_layout = "joint-local";
  std::string g_layout = "joint-local";
  double beta = -1.0;  // < 0: the scale's default (same below)
  double lambda = -1.0;
  double finetune_lr = -1.0;
  long finetune_epochs = -1;
  std::size_t refine_rounds = 1;
  std::vector<std::string> unseen_objects;
  bool json = false;
};

CalibrationScale parse_scale(const std::string& scale) {
  if (scale == "tiny") return CalibrationScale::Tiny;
  if (scale == "quick") return CalibrationScale::Quick;
  if (scale == "paper") return CalibrationScale::Paper;
  throw ConfigError("--scale '" + scale + "': expected tiny, quick or paper");
}

learn::MlpLayout parse_layout(const std::string& flag, const std::string& value) {
  if (value == "joint-local") return learn::MlpLayout::JointLocal;
  if (value == "dense") return learn::MlpLayout::Dense;
  throw ConfigError(flag + " '" + value + "': expected joint-local or dense");
}

void print_text(const nlohmann::json& j) {
  std::printf("calibration on the sim rig: %llu paired episodes, %llu held-out, %.1f s\n",
              static_cast<unsigned long long>(j["paired_episodes"].get<std::uint64_t>()),
              static_cast<unsigned long long>(j["heldout_episodes"].get<std::uint64_t>()),
              j["wall_s"].get<double>());
  std::printf("%-12s %14s %14s %14s %14s\n", "mapping", "free_rmse_rad", "contact_rmse", "free_max",
              "contact_max");
  for (const auto& [name, m] : j["mappings"].items()) {
    std::printf("%-12s %14.5f %14.5f %14.5f %14.5f\n", name.c_str(),
                m["free_rmse_rad"].get<double>(), m["contact_rmse_rad"].get<double>(),
                m["free_max_abs_rad"].get<double>(), m["contact_max_abs_rad"].get<double>());
  }
}

int run_calibrate(const GlobalOptions& global, const CalibrateOptions& o) {
  if (o.rig != "sim")
    throw ConfigError("unknown rig '" + o.rig +
                      "': calibration runs on the simulated rig ('sim') only");
  CalibrationOptions options = calibration_options(parse_scale(o.scale));
  options.seed = o.seed;
  if (o.history_k > 0) options.history_length = o.history_k;
  options.f_layout = parse_layout("--f-layout", o.f_layout);
  options.g_layout = parse_layout("--g-layout", o.g_layout);
  if (o.beta >= 0.0) options.finetune_beta = o.beta;
  if (o.lambda >= 0.0) options.finetune_lambda = o.lambda;
  if (o.finetune_lr > 0.0) options.finetune_learning_rate = o.finetune_lr;
  if (o.finetune_epochs > 0) options.finetune_epochs = static_cast<std::size_t>(o.finetune_epochs);
  options.refine_rounds = o.refine_rounds;
  for (const std::string& name : o.unseen_objects) {
    const std::optional<SimObject> object = object_from_name(name);
    if (!object || *object == SimObject::FreeSpace) {
      std::string known;
      for (const SimObject c : kCalibrationObjects) known += " " + std::string(object_name(c));
      throw ConfigError("--unseen-object '" + name + "': not a calibration object; choose from" +
                        known);
    }
    options.unseen_objects.push_back(*object);
  }
  // Signals are blocked before the watcher starts, so only it sees Ctrl-C.
  block_stop_signals();
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done.load()) {
      if (interrupted_within(50)) {
        cancel.store(true);
        std::cerr << "calibrate: interrupted, stopping after the current step\n";
        return;
      }
    }
  });
  CalibrationReport report;
  try {
    report = run_calibration(
        options,
        [](const CalibrationProgress& p) {
          // Babbling reports every 1000 ticks; one line per simulated 10 s is plenty.
          if (p.stage == CalibrationStage::Babbling && (p.has_sample || p.done % 10000 != 0))
            return;
          std::cerr << describe(p) << "\n";
        },
        &cancel);
  } catch (...) {
    done.store(true);
    watcher.join();
    throw;
  }
  done.store(true);
  watcher.join();
  const nlohmann::json j = to_json(report);
  if (global.json || o.json) {
    std::cout << j.dump(2) << std::endl;
  } else if (!report.cancelled) {
    print_text(j);
  }
  return report.cancelled ? 130 : 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<CalibrateOptions>();
  auto* cmd = app.add_subcommand("calibrate", "encoder-to-command mapping calibration");
  cmd->require_subcommand(1);
  auto* all = cmd->add_subcommand(
      "all",
      "babbling, f0, paired replay, forward model, Eq. 1; P-/P+/polynomial on held-out grasps");
  all->add_option("--rig", opts->rig, "which rig (sim)");
  all->add_option("--scale", opts->scale, "tiny (test), quick (minutes) or paper (250 episodes)");
  all->add_option("--seed", opts->seed, "seed of babbling, grasps and training");
  all->add_option("--history-k", opts->history_k, "K previous encoder readings in f's input");
  all->add_option("--f-layout", opts->f_layout, "f's network: joint-local (default) or dense");
  all->add_option("--g-layout", opts->g_layout, "g's network: joint-local (default) or dense");
  all->add_option("--beta", opts->beta, "Eq. 1 beta (pull toward the replayed commands)");
  all->add_option("--lambda", opts->lambda, "Eq. 1 lambda (command smoothness)");
  all->add_option("--finetune-lr", opts->finetune_lr, "fine-tuning learning rate");
  all->add_option("--finetune-epochs", opts->finetune_epochs, "fine-tuning epochs");
  all->add_option("--refine-rounds", opts->refine_rounds,
                  "replay-and-refine rounds of M.2 (2 = one more round)");
  all->add_option("--unseen-object", opts->unseen_objects,
                  "leave this object out of paired training and only evaluate on it (repeatable)");
  all->add_flag("--json", opts->json, "machine-readable output");
  all->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_calibrate(g, *opts); }; });
}

}  // namespace seedumi::cli
