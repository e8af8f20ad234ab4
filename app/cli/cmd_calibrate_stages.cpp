// seedumi calibrate babble   --rig sim [--seconds S] [--seed N] [--json]
// seedumi calibrate fit      --babbling UID... [--epochs N] [--history-k K] [--activate] [--json]
// seedumi calibrate finetune --mapping UID [--babbling UID...] [--beta B] [--lambda L]
//                            [--epochs N] [--lr X] [--activate] [--json]
// seedumi calibrate evaluate --mapping UID... [--polynomial-of UID] --episodes HUMAN_UID...
// Each prints what it made (an episode or mapping uid, or the scores), or JSON with --json.
#include "app/cli/cmd_calibrate_stages.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/pipelines/calibration/catalog_stages.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

constexpr int kExitCancelled = 130;

// One stderr line per event; babbling reports every 1000 ticks, one line per 10 s is plenty.
void print_progress(const char* command, const CalibrationProgress& p) {
  if (p.stage == CalibrationStage::Babbling && p.done % 10000 != 0) return;
  std::cerr << "[" << command << "] " << stage_name(p.stage) << " " << p.done << "/" << p.total
            << " " << p.unit;
  if (!p.detail.empty()) std::cerr << " " << p.detail;
  if (p.val_loss) std::cerr << " loss " << *p.val_loss;
  std::cerr << "\n";
}

StageControl control_for(const char* command, const CancelWatch& watch) {
  StageControl c;
  c.cancel = watch.token();
  c.progress = [command](const CalibrationProgress& p) { print_progress(command, p); };
  return c;
}

void emit(const GlobalOptions& global, bool json, const nlohmann::json& j,
          const std::string& text) {
  if (global.json || json) {
    std::cout << j.dump(2) << std::endl;
  } else if (!text.empty()) {
    std::cout << text << std::endl;
  }
}

// --activate: only a mapping that passed validation; exit 4 like `calibrate all` otherwise.
int maybe_activate(CliContext& ctx, const MappingRecord& m, bool activate, nlohmann::json& j) {
  j["active"] = false;
  if (!activate) return 0;
  if (m.validation == MappingValidation::Failed) {
    std::cerr << "calibrate: " << m.uid << " failed validation (" << m.notes
              << "); stored as rejected, not activated\n";
    return 4;
  }
  ctx.catalog().activate_mapping(m.uid);
  j["active"] = true;
  std::cerr << "calibrate: " << m.uid << " is now the active mapping of rig '" << m.rig << "'\n";
  return 0;
}

nlohmann::json mapping_json(const CliContext& ctx, const MappingRecord& m) {
  return {{"uid", m.uid},
          {"kind", m.kind},
          {"rig", m.rig},
          {"parent_uid", m.parent_uid},
          {"folder", (ctx.root().path() / m.relative_path).string()},
          {"validation", m.validation == MappingValidation::Passed ? "passed" : "failed"},
          {"notes", m.notes}};
}

// ---- babble ------------------------------------------------------------------------------

struct BabbleCli {
  std::string rig = "sim";
  double seconds = 0.0;  // 0: the protocol's length
  long long seed = -1;   // < 0: the protocol's
  bool json = false;
};

int run_babble(const GlobalOptions& global, const BabbleCli& o) {
  CliContext ctx(global);
  BabbleStageOptions options;
  options.rig = o.rig;
  if (o.seconds != 0.0) options.duration_s = o.seconds;
  if (o.seed >= 0) options.seed = static_cast<std::uint64_t>(o.seed);
  CancelWatch watch("calibrate babble: interrupted, stopping");
  const BabbleStageResult r =
      babble_to_catalog(ctx.root(), ctx.catalog(), options, control_for("babble", watch));
  nlohmann::json j{{"episode_uid", r.episode_uid},
                   {"session_uid", r.session_uid},
                   {"status", std::string(episode_status_name(r.status))},
                   {"folder", r.folder.string()},
                   {"samples", r.samples},
                   {"duration_s", r.duration_s},
                   {"guard", format_guard_status(r.guard)},
                   {"cancelled", r.cancelled}};
  if (r.cancelled) {
    std::cerr << "calibrate babble: cancelled; "
              << (r.episode_uid.empty()
                      ? "nothing was recorded"
                      : "the partial episode " + r.episode_uid + " is in the bin (recovered)")
              << "\n";
    if (global.json || o.json) std::cout << j.dump(2) << std::endl;
    return kExitCancelled;
  }
  std::cerr << "calibrate babble: " << r.samples << " ticks (" << r.duration_s
            << " s simulated) recorded as " << r.folder.string() << "\n";
  emit(global, o.json, j, r.episode_uid);
  return 0;
}

// ---- fit -----------------------------------------------------------------------------------

// The flags bind straight to the stage's options, so the stage's defaults are the CLI's.
struct FitCli {
  FitStageOptions stage;
  std::string history_memory = "off";
  bool activate = false;
  bool json = false;
};

int run_fit(const GlobalOptions& global, const FitCli& o) {
  FitStageOptions stage = o.stage;
  const auto memory = history_memory_from_name(o.history_memory);
  if (!memory)
    throw ConfigError("--history-memory '" + o.history_memory + "': expected off or contact-onset");
  stage.history_memory = *memory;
  CliContext ctx(global);
  CancelWatch watch("calibrate fit: interrupted, stopping after the current batch");
  const FitStageResult r =
      fit_from_babbling(ctx.root(), ctx.catalog(), stage, control_for("fit", watch));
  if (r.cancelled) {
    std::cerr << "calibrate fit: cancelled; no mapping was stored\n";
    return kExitCancelled;
  }
  nlohmann::json j = mapping_json(ctx, r.mapping);
  j["training_rows"] = r.rows;
  j["val_loss"] = r.val_loss;
  j["epochs_run"] = r.epochs_run;
  j["babbling_episodes"] = o.stage.babbling_uids;
  std::cerr << "calibrate fit: f_θ0 on " << r.rows << " rows, val loss " << r.val_loss
            << ", stored in " << r.folder.string() << "\n";
  const int code = maybe_activate(ctx, r.mapping, o.activate, j);
  emit(global, o.json, j, r.mapping.uid);
  return code;
}

// ---- finetune ----------------------------------------------------------------------------

struct FinetuneCli {
  FinetuneStageOptions stage;
  bool activate = false;
  bool json = false;
};

int run_finetune(const GlobalOptions& global, const FinetuneCli& o) {
  CliContext ctx(global);
  CancelWatch watch("calibrate finetune: interrupted, stopping after the current batch");
  const FinetuneStageResult r =
      finetune_from_replays(ctx.root(), ctx.catalog(), o.stage, control_for("finetune", watch));
  if (r.cancelled) {
    std::cerr << "calibrate finetune: cancelled; no mapping was stored\n";
    return kExitCancelled;
  }
  nlohmann::json j = mapping_json(ctx, r.mapping);
  j["replay_uids"] = r.replay_uids;
  j["human_uids"] = r.human_uids;
  j["paired_rows"] = r.paired_rows;
  j["g_val_loss"] = r.g_val_loss;
  j["finetune_loss"] = r.finetune_loss;
  std::cerr << "calibrate finetune: Eq. 1 on " << r.paired_rows << " paired rows from "
            << r.replay_uids.size() << " replays, stored in " << r.folder.string() << "\n";
  const int code = maybe_activate(ctx, r.mapping, o.activate, j);
  emit(global, o.json, j, r.mapping.uid);
  return code;
}

// ---- evaluate ----------------------------------------------------------------------------

struct EvaluateCli {
  EvaluateStageOptions stage;
  bool json = false;
};

// Rows counted as (sample, joint) pairs / 20, so an object's line counts its own rows.
void print_score_row(const std::string& name, const TrackingMetrics& m) {
  const auto rows = [](const TrackingErrorStats& e) { return e.overall_samples / kJointCount; };
  std::printf("%-44s %7zu %7zu %7zu %9.5f %9.5f %9.5f %9.5f %9.5f %9.5f\n", name.c_str(),
              rows(m.all), rows(m.contact), rows(m.hold), m.all.overall_rmse_rad,
              m.free_space.overall_rmse_rad, m.contact.overall_rmse_rad, m.hold.overall_rmse_rad,
              m.moving.overall_rmse_rad, m.contact_excess.overall_rad);
}

void print_scores(const EvaluateStageResult& r) {
  std::printf("contact: %s\n", r.contact_source.c_str());
  std::printf("hold: every human encoder moved < %.3f rad/s over a %.3f s window\n",
              r.hold_rule.max_speed_rad_s, r.hold_rule.window_s);
  std::printf("%-44s %7s %7s %7s %9s %9s %9s %9s %9s %9s\n", "mapping (RMSE, rad)", "rows",
              "contact", "hold", "all", "free", "contact", "hold", "moving", "excess");
  for (const MappingScore& s : r.scores) {
    print_score_row(s.name, s.metrics);
    for (const auto& [object, m] : s.per_object) print_score_row("  " + object, m);
  }
  for (const auto& v : r.verdicts)
    std::printf("verdict on %s against %s: %s\n", v.p_plus.c_str(), v.p_minus.c_str(),
                v.verdict.passed() ? "passed" : ("FAILED: " + v.verdict.why).c_str());
}

int run_evaluate(const GlobalOptions& global, const EvaluateCli& o) {
  CliContext ctx(global);
  CancelWatch watch("calibrate evaluate: interrupted, stopping after the current tick");
  const EvaluateStageResult r =
      evaluate_mappings(ctx.root(), ctx.catalog(), o.stage, control_for("evaluate", watch));
  if (global.json || o.json) {
    std::cout << to_json(r).dump(2) << std::endl;
  } else {
    print_scores(r);
  }
  if (!r.error.empty()) {
    std::cerr << "seedumi: error: " << r.error << "\n";
    return 2;
  }
  if (r.cancelled) {
    std::cerr << "calibrate evaluate: cancelled; the replays recorded so far are kept\n";
    return kExitCancelled;
  }
  return 0;
}

}  // namespace

void add_calibrate_stage_commands(CLI::App& calibrate, Runner& run) {
  {
    auto o = std::make_shared<BabbleCli>();
    auto* c = calibrate.add_subcommand(
        "babble", "M.1: motor babbling on the robot, recorded as a babbling episode");
    c->add_option("--rig", o->rig, "which robot (sim)");
    c->add_option("--seconds", o->seconds,
                  "simulated seconds (default: the protocol's ~200 s, every joint once)");
    c->add_option("--seed", o->seed, "seed of the protocol's random draws");
    c->add_flag("--json", o->json, "machine-readable output");
    c->callback([o, &run] { run = [o](const GlobalOptions& g) { return run_babble(g, *o); }; });
  }
  {
    auto o = std::make_shared<FitCli>();
    auto* c = calibrate.add_subcommand(
        "fit", "M.1: f0 and the polynomial from babbling episodes; stored as a p_minus mapping");
    c->add_option("--rig", o->stage.rig, "the rig the mapping is for (sim)");
    c->add_option("--babbling", o->stage.babbling_uids, "babbling episode uids")->required();
    c->add_option("--epochs", o->stage.epochs,
                  "f0 training epochs (early stopping may end sooner)");
    c->add_option("--history-k", o->stage.history_length_k,
                  "K previous encoder readings in f's input");
    c->add_option("--history-memory", o->history_memory,
                  "longer-memory features: off (default) or contact-onset (fine-tuning and "
                  "replay take it from the stored model)");
    c->add_option("--polynomial-degree", o->stage.polynomial_degree,
                  "degree of the per-joint polynomial baseline (1..12)");
    c->add_option("--seed", o->stage.seed, "training seed");
    c->add_flag("--activate", o->activate, "make it the rig's active mapping");
    c->add_flag("--json", o->json, "machine-readable output");
    c->callback([o, &run] { run = [o](const GlobalOptions& g) { return run_fit(g, *o); }; });
  }
  {
    auto o = std::make_shared<FinetuneCli>();
    auto* c = calibrate.add_subcommand(
        "finetune",
        "M.2: g and Eq. 1 from the replays a mapping drove; stored as a p_plus mapping");
    c->add_option("--mapping", o->stage.mapping_uid, "the mapping to fine-tune (catalog uid)")
        ->required();
    c->add_option("--babbling", o->stage.babbling_uids,
                  "babbling episodes whose rows g also learns from");
    c->add_option("--beta", o->stage.beta, "Eq. 1 beta (pull toward the replayed commands)");
    c->add_option("--lambda", o->stage.lambda, "Eq. 1 lambda (command smoothness)");
    c->add_option("--epochs", o->stage.epochs, "Eq. 1 epochs");
    c->add_option("--g-epochs", o->stage.g_epochs, "forward model g training epochs");
    c->add_option("--lr", o->stage.learning_rate, "Eq. 1 learning rate");
    c->add_option("--seed", o->stage.seed, "training seed");
    c->add_flag("--activate", o->activate, "make it the rig's active mapping");
    c->add_flag("--json", o->json, "machine-readable output");
    c->callback([o, &run] { run = [o](const GlobalOptions& g) { return run_finetune(g, *o); }; });
  }
  {
    auto o = std::make_shared<EvaluateCli>();
    auto* c = calibrate.add_subcommand("evaluate",
                                       "replay held-out human episodes through mappings; "
                                       "encoder-tracking errors, free vs contact");
    c->add_option("--rig", o->stage.rig, "which robot (sim)");
    c->add_option("--mapping", o->stage.mapping_uids, "mapping uids (catalog)");
    c->add_option("--polynomial-of", o->stage.polynomial_of,
                  "also evaluate the polynomial baseline stored with this mapping");
    c->add_option("--episodes", o->stage.human_uids, "held-out human_demo episode uids")
        ->required();
    c->add_option("--contact-effort-fraction", o->stage.contact_effort_fraction,
                  "for demos without the human side's ground-truth contact: contact when some "
                  "joint's |effort| exceeds this fraction of its limit in the first mapping's "
                  "replay");
    c->add_flag("--json", o->json, "machine-readable output");
    c->callback([o, &run] { run = [o](const GlobalOptions& g) { return run_evaluate(g, *o); }; });
  }
}

}  // namespace seedumi::cli
