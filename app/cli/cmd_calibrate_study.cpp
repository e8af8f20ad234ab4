// seedumi calibrate study (see cmd_calibrate_study.hpp).
#include "app/cli/cmd_calibrate_study.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli/cancel_watch.hpp"
#include "app/pipelines/calibration/calibration_study.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

struct StudyCliOptions {
  std::string kind;
  std::string rig = "sim";
  std::string scale = "tiny";
  std::uint64_t seed = 1;
  std::vector<std::string> objects;
  std::vector<std::size_t> demos;
  std::string out;
  std::size_t f_epochs = 0;  // 0: the scale's default (same below)
  std::size_t g_epochs = 0;
  std::size_t finetune_epochs = 0;
  std::size_t refine_rounds = 0;
  std::size_t heldout_grasps = 0;
  std::size_t test_grasps = 0;
  bool json = false;
};

StudyOptions study_options(const StudyCliOptions& o) {
  StudyOptions s;
  const std::optional<StudyKind> kind = study_from_name(o.kind);
  if (!kind)
    throw ConfigError("calibrate study '" + o.kind + "': expected leave-one-out, unseen or labour");
  s.kind = *kind;
  const std::optional<CalibrationScale> scale = scale_from_name(o.scale);
  if (!scale || *scale == CalibrationScale::Paper)
    throw ConfigError("--scale '" + o.scale + "': a study runs at tiny or quick");
  if (o.out.empty()) throw ConfigError("--out: give the folder the study writes its table into");
  s.scale = o.scale;
  s.base = calibration_options(*scale);
  if (o.f_epochs > 0) s.base.f_epochs = o.f_epochs;
  if (o.g_epochs > 0) s.base.g_epochs = o.g_epochs;
  if (o.finetune_epochs > 0) s.base.finetune_epochs = o.finetune_epochs;
  if (o.refine_rounds > 0) s.base.refine_rounds = o.refine_rounds;
  if (o.heldout_grasps > 0) s.base.heldout_grasps_per_object = o.heldout_grasps;
  if (o.test_grasps > 0) s.base.test_grasps_per_object = o.test_grasps;
  s.seed = o.seed;
  s.objects = o.objects;
  s.demos = o.demos;
  s.rig = o.rig;
  return s;
}

void print_rows(const StudyResult& r) {
  std::printf("%-24s %-26s %5s %9s %9s %7s %9s %9s %7s  %s\n", "run", "object", "demos", "P- cont",
              "P+ cont", "ratio", "P- free", "P+ free", "ratio", "goal");
  for (const StudyRow& row : r.rows)
    std::printf("%-24s %-26s %5zu %9.5f %9.5f %7.2f %9.5f %9.5f %7.2f  %s\n", row.run.c_str(),
                row.object.c_str(), row.paired_demos, row.p_minus_contact_rad,
                row.p_plus_contact_rad, row.contact_ratio(), row.p_minus_free_rad,
                row.p_plus_free_rad, row.free_ratio(), row.goal_met() ? "met" : "MISSED");
}

int run_study(const GlobalOptions& global, const StudyCliOptions& o) {
  const StudyOptions options = study_options(o);
  const std::vector<StudyRun> plan = plan_study(options);  // bad names fail before any run
  const std::filesystem::path out(o.out);
  CliContext ctx(global);
  StudyResult result;
  {
    CancelWatch watch("calibrate study: interrupted, stopping after the current step");
    std::cerr << "calibrate study " << study_name(options.kind) << ": " << plan.size()
              << " run(s), tables in " << out.string() << "\n";
    result = run_calibration_study(
        ctx.root(), ctx.catalog(), options,
        [](std::size_t run, std::size_t runs, const std::string& label,
           const CalibrationProgress& p) {
          if (p.stage == CalibrationStage::Babbling && (p.sample || p.done % 50000 != 0)) return;
          if (p.stage == CalibrationStage::Recording) return;
          std::cerr << "run " << run + 1 << "/" << runs << " (" << label << ") " << describe(p)
                    << "\n";
        },
        [&out](const StudyResult& so_far) {
          write_study_outputs(so_far, out);
          std::cerr << "calibrate study: " << so_far.run_reports.size() << " of "
                    << so_far.plan.size() << " runs done, written to " << out.string() << "\n";
        },
        watch.token());
  }
  write_study_outputs(result, out);  // also when cancelled: the finished runs are kept
  if (global.json || o.json)
    std::cout << to_json(result).dump(2) << std::endl;
  else
    print_rows(result);
  return result.cancelled ? 130 : 0;
}

}  // namespace

void add_calibrate_study_command(CLI::App& calibrate, Runner& run) {
  auto opts = std::make_shared<StudyCliOptions>();
  auto* cmd = calibrate.add_subcommand(
      "study",
      "generalisation studies: leave-one-out, unseen objects, calibration labour (test split)");
  cmd->add_option("kind", opts->kind, "leave-one-out, unseen or labour")->required();
  cmd->add_option("--rig", opts->rig, "which rig (sim)");
  cmd->add_option("--scale", opts->scale, "tiny (default) or quick");
  cmd->add_option("--seed", opts->seed, "the study's seed (each run derives its own)");
  cmd->add_option("--objects", opts->objects,
                  "leave-one-out: objects to leave out (default: every calibration object); "
                  "unseen: objects kept out of training")
      ->delimiter(',');
  cmd->add_option("--demos", opts->demos, "labour: paired demos per run, e.g. 5,10,25,50")
      ->delimiter(',');
  cmd->add_option("--out", opts->out, "folder for study.md/.csv/.json/.png")->required();
  cmd->add_option("--f-epochs", opts->f_epochs, "epochs of f_θ0 on babbling");
  cmd->add_option("--g-epochs", opts->g_epochs, "epochs of g_φ per round");
  cmd->add_option("--finetune-epochs", opts->finetune_epochs, "fine-tuning epochs per round");
  cmd->add_option("--refine-rounds", opts->refine_rounds, "replay-and-refine rounds of M.2");
  cmd->add_option("--heldout-grasps", opts->heldout_grasps, "validation grasps per object");
  cmd->add_option("--test-grasps", opts->test_grasps, "test grasps per object");
  cmd->add_flag("--json", opts->json, "machine-readable output");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_study(g, *opts); }; });
}

}  // namespace seedumi::cli
