// The generalisation studies of the calibration (see calibration_study.hpp).
#include "app/pipelines/calibration/calibration_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "app/pipelines/calibration/calibration_study_charts.hpp"
#include "app/pipelines/calibration/catalog_calibration.hpp"
#include "core/errors.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {
namespace {

std::string known_objects() {
  std::string known;
  for (const SimObject c : kCalibrationObjects) known += " " + std::string(object_name(c));
  return known;
}

// A name the sim knows as an object (free space is none): a calibration object, left out of
// training here, or a data-file object in no calibration set (resources/sim/objects/), which
// the run evaluates only.
void require_sim_object(const std::string& name) {
  const std::optional<SimObject> o = object_from_name(name);
  if (!o || *o == SimObject::FreeSpace)
    throw ConfigError("study: unknown object '" + name + "'; the sim knows" + known_objects());
}

std::vector<std::string> all_objects() {
  std::vector<std::string> out;
  for (const SimObject c : kCalibrationObjects) out.emplace_back(object_name(c));
  return out;
}

void refuse(bool given, const char* flag, StudyKind kind) {
  if (given)
    throw ConfigError(std::string("study ") + study_name(kind) + ": " + flag +
                      " does not apply to this study");
}

StudyRun make_run(const StudyOptions& o, std::size_t index, std::string label) {
  StudyRun r;
  r.label = std::move(label);
  r.options = o.base;
  r.options.seed = study_run_seed(o.seed, o.kind, index);
  r.options.unseen_objects.clear();
  // The units follow the run's seed unless the caller fixed them for the whole study.
  return r;
}

std::vector<StudyRun> plan_leave_one_out(const StudyOptions& o) {
  refuse(!o.demos.empty(), "--demos", o.kind);
  const std::vector<std::string> objects = o.objects.empty() ? all_objects() : o.objects;
  std::vector<StudyRun> plan;
  for (const std::string& object : objects) {
    require_sim_object(object);
    StudyRun r = make_run(o, plan.size(), object);
    r.options.unseen_objects = {object};
    r.scored_objects = {object};
    plan.push_back(std::move(r));
  }
  return plan;
}

std::vector<StudyRun> plan_unseen(const StudyOptions& o) {
  refuse(!o.demos.empty(), "--demos", o.kind);
  if (o.objects.empty())
    throw ConfigError("study unseen: name the objects with --objects (the sim knows" +
                      known_objects() + ")");
  for (const std::string& object : o.objects) require_sim_object(object);
  std::string label;
  for (const std::string& object : o.objects) label += (label.empty() ? "" : "+") + object;
  StudyRun r = make_run(o, 0, label);
  r.options.unseen_objects = o.objects;
  r.scored_objects = o.objects;
  return {r};
}

std::vector<StudyRun> plan_labour(const StudyOptions& o) {
  refuse(!o.objects.empty(), "--objects", o.kind);
  if (o.demos.empty()) throw ConfigError("study labour: give the paired demos per run, --demos");
  const std::size_t n_objects = kCalibrationObjects.size();
  std::vector<StudyRun> plan;
  for (const std::size_t demos : o.demos) {
    if (demos == 0 || demos % n_objects != 0)
      throw ConfigError("study labour: --demos " + std::to_string(demos) +
                        " is not a positive multiple of the " + std::to_string(n_objects) +
                        " calibration objects");
    StudyRun r = make_run(o, plan.size(), std::to_string(demos) + " demos");
    r.options.train_grasps_per_object = demos / n_objects;
    plan.push_back(std::move(r));
  }
  return plan;
}

const TrackingMetrics& object_metrics(const MappingEvaluation& m, const std::string& object) {
  const auto it = m.per_object.find(object);
  if (it == m.per_object.end())
    throw Error("study: the test split scored no '" + object + "' episode of " + m.name);
  return it->second;
}

StudyRow row_of(const StudyOptions& o, const StudyRun& run, const CalibrationReport& report) {
  StudyRow row;
  row.run = run.label;
  row.split = split_name(DataSplit::Test);
  row.paired_demos = report.train_seeds.size();
  row.run_seed = run.options.seed;
  row.goal_contact_ratio = o.kind == StudyKind::Labour ? kLabourContactGoal : kLeftOutContactGoal;
  row.free_must_not_worsen = o.kind != StudyKind::Labour;
  return row;
}

// The test split's P- and P+ on each scored object, or averaged over every object.
std::vector<StudyRow> rows_of(const StudyOptions& o, const StudyRun& run,
                              const CalibrationReport& report) {
  const MappingEvaluation* minus = find_evaluation(report, "p_minus", DataSplit::Test);
  const MappingEvaluation* plus = find_evaluation(report, "p_plus", DataSplit::Test);
  if (minus == nullptr || plus == nullptr)
    throw Error("study: run '" + run.label + "' has no test-split evaluation");
  std::vector<StudyRow> rows;
  for (const std::string& object : run.scored_objects) {
    StudyRow row = row_of(o, run, report);
    row.object = object;
    const TrackingMetrics& m = object_metrics(*minus, object);
    const TrackingMetrics& p = object_metrics(*plus, object);
    row.p_minus_contact_rad = m.contact.overall_rmse_rad;
    row.p_plus_contact_rad = p.contact.overall_rmse_rad;
    row.p_minus_free_rad = m.free_space.overall_rmse_rad;
    row.p_plus_free_rad = p.free_space.overall_rmse_rad;
    rows.push_back(row);
  }
  if (!run.scored_objects.empty()) return rows;
  // The objects' mean: each object's RMSE counts once, however many rows it has.
  StudyRow row = row_of(o, run, report);
  row.object = std::string(kObjectsMean);
  const double n = static_cast<double>(minus->per_object.size());
  for (const auto& [object, m] : minus->per_object) {
    const TrackingMetrics& p = object_metrics(*plus, object);
    row.p_minus_contact_rad += m.contact.overall_rmse_rad / n;
    row.p_plus_contact_rad += p.contact.overall_rmse_rad / n;
    row.p_minus_free_rad += m.free_space.overall_rmse_rad / n;
    row.p_plus_free_rad += p.free_space.overall_rmse_rad / n;
  }
  rows.push_back(row);
  return rows;
}

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw IoError("cannot write " + file.string());
}

std::string goal_text(const StudyRow& r) {
  std::string g = "contact <= " + fixed(r.goal_contact_ratio, 1) + "x";
  if (r.free_must_not_worsen) g += ", free <= 1.0x";
  return g;
}

std::string markdown(const StudyResult& r) {
  std::string md = "# Calibration study: " + study_name(r.options.kind) + "\n\n";
  md += "Scale " + r.options.scale + ", study seed " + std::to_string(r.options.seed) + ", " +
        std::to_string(r.run_reports.size()) + " of " + std::to_string(r.plan.size()) + " runs" +
        (r.cancelled ? " (cancelled)" : "") +
        ". Every figure is the run's TEST split (grasp seeds no other split or run uses), "
        "encoder-tracking RMSE in rad, contact by the human side's ground truth.\n\n";
  md +=
      "| run | object | split | paired demos | P- contact | P+ contact | P+/P- contact | "
      "P- free | P+ free | P+/P- free | goal | met |\n";
  md += "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const StudyRow& row : r.rows)
    md += "| " + row.run + " | " + row.object + " | " + row.split + " | " +
          std::to_string(row.paired_demos) + " | " + fixed(row.p_minus_contact_rad, 4) + " | " +
          fixed(row.p_plus_contact_rad, 4) + " | " + fixed(row.contact_ratio(), 2) + " | " +
          fixed(row.p_minus_free_rad, 4) + " | " + fixed(row.p_plus_free_rad, 4) + " | " +
          fixed(row.free_ratio(), 2) + " | " + goal_text(row) + " | " +
          (row.goal_met() ? "yes" : "**no**") + " |\n";
  return md;
}

std::string csv(const StudyResult& r) {
  std::string out =
      "run,object,split,paired_demos,run_seed,p_minus_contact_rad,p_plus_contact_rad,"
      "contact_ratio,p_minus_free_rad,p_plus_free_rad,free_ratio,goal_contact_ratio,"
      "free_must_not_worsen,goal_met\n";
  for (const StudyRow& row : r.rows)
    out += "\"" + row.run + "\",\"" + row.object + "\"," + row.split + "," +
           std::to_string(row.paired_demos) + "," + std::to_string(row.run_seed) + "," +
           fixed(row.p_minus_contact_rad, 6) + "," + fixed(row.p_plus_contact_rad, 6) + "," +
           fixed(row.contact_ratio(), 4) + "," + fixed(row.p_minus_free_rad, 6) + "," +
           fixed(row.p_plus_free_rad, 6) + "," + fixed(row.free_ratio(), 4) + "," +
           fixed(row.goal_contact_ratio, 2) + "," + (row.free_must_not_worsen ? "1" : "0") + "," +
           (row.goal_met() ? "1" : "0") + "\n";
  return out;
}

std::string file_label(std::string label) {
  for (char& c : label)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  return label;
}

}  // namespace

std::string study_name(StudyKind kind) {
  switch (kind) {
    case StudyKind::LeaveOneOut:
      return "leave-one-out";
    case StudyKind::Unseen:
      return "unseen";
    case StudyKind::Labour:
      return "labour";
  }
  return "unknown";
}

std::optional<StudyKind> study_from_name(std::string_view name) {
  for (const StudyKind k : {StudyKind::LeaveOneOut, StudyKind::Unseen, StudyKind::Labour})
    if (study_name(k) == name) return k;
  return std::nullopt;
}

bool StudyRow::goal_met() const {
  if (!std::isfinite(contact_ratio()) || contact_ratio() > goal_contact_ratio) return false;
  return !free_must_not_worsen || p_plus_free_rad <= p_minus_free_rad;
}

std::uint64_t study_run_seed(std::uint64_t seed, StudyKind kind, std::size_t index) {
  // Above every seed a single `calibrate all` is usually given, 1000 runs per study and seed.
  constexpr std::uint64_t kStudyBase = 1'000'000;
  constexpr std::uint64_t kRunsPerStudy = 1000;
  return kStudyBase + (seed * 4 + static_cast<std::uint64_t>(kind)) * kRunsPerStudy + index;
}

std::vector<StudyRun> plan_study(const StudyOptions& o) {
  switch (o.kind) {
    case StudyKind::LeaveOneOut:
      return plan_leave_one_out(o);
    case StudyKind::Unseen:
      return plan_unseen(o);
    case StudyKind::Labour:
      return plan_labour(o);
  }
  throw ConfigError("study: unknown kind");
}

StudyResult run_calibration_study(const DataRoot& root, Catalog& catalog,
                                  const StudyOptions& options, const StudyProgressFn& progress,
                                  const std::function<void(const StudyResult&)>& after_run,
                                  const CancelToken& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyResult result;
  result.options = options;
  result.plan = plan_study(options);
  for (std::size_t i = 0; i < result.plan.size(); ++i) {
    if (cancel.cancelled()) {
      result.cancelled = true;
      break;
    }
    const StudyRun& run = result.plan[i];
    const CalibrationReport report = run_calibration_over_catalog(
        root, catalog, options.rig, run.options,
        [&](const CalibrationProgress& p) {
          if (progress) progress(i, result.plan.size(), run.label, p);
        },
        cancel);
    if (report.cancelled) {
      result.cancelled = true;
      break;
    }
    for (StudyRow& row : rows_of(options, run, report)) result.rows.push_back(std::move(row));
    result.run_reports.push_back(to_json(report));
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (after_run) after_run(result);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

nlohmann::json to_json(const StudyResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const StudyRow& row : r.rows)
    rows.push_back({{"run", row.run},
                    {"object", row.object},
                    {"split", row.split},
                    {"paired_demos", row.paired_demos},
                    {"run_seed", row.run_seed},
                    {"p_minus_contact_rmse_rad", row.p_minus_contact_rad},
                    {"p_plus_contact_rmse_rad", row.p_plus_contact_rad},
                    {"contact_ratio", row.contact_ratio()},
                    {"p_minus_free_rmse_rad", row.p_minus_free_rad},
                    {"p_plus_free_rmse_rad", row.p_plus_free_rad},
                    {"free_ratio", row.free_ratio()},
                    {"goal_contact_ratio", row.goal_contact_ratio},
                    {"free_must_not_worsen", row.free_must_not_worsen},
                    {"goal_met", row.goal_met()}});
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < r.plan.size(); ++i) {
    const StudyRun& run = r.plan[i];
    runs.push_back({{"label", run.label},
                    {"seed", run.options.seed},
                    {"unseen_objects", run.options.unseen_objects},
                    {"train_grasps_per_object", run.options.train_grasps_per_object},
                    {"done", i < r.run_reports.size()}});
    if (i < r.run_reports.size()) {
      const nlohmann::json& rep = r.run_reports[i];
      runs.back()["splits"] = rep.at("splits");
      runs.back()["exo_units"] = rep.at("exo_units");
      runs.back()["wall_s"] = rep.at("wall_s");
    }
  }
  return {{"study", study_name(r.options.kind)},
          {"scale", r.options.scale},
          {"seed", r.options.seed},
          {"split", split_name(DataSplit::Test)},
          {"cancelled", r.cancelled},
          {"wall_s", r.wall_s},
          {"options", to_json(r.options.base)},
          {"runs", std::move(runs)},
          {"rows", std::move(rows)}};
}

void write_study_outputs(const StudyResult& r, const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out / "runs", ec);
  if (ec) throw IoError("cannot create " + (out / "runs").string() + ": " + ec.message());
  write_text(out / "study.md", markdown(r));
  write_text(out / "study.csv", csv(r));
  write_text(out / "study.json", to_json(r).dump(2) + "\n");
  for (std::size_t i = 0; i < r.run_reports.size(); ++i)
    write_text(out / "runs" / (std::to_string(i + 1) + "-" + file_label(r.plan[i].label) + ".json"),
               r.run_reports[i].dump(1) + "\n");
  write_study_png(r, out / "study.png");
}

}  // namespace seedumi
