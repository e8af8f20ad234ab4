#pragma once
// Generalisation studies of the calibration (issue 14): each is a series of whole calibration
// runs (run_calibration_over_catalog) scored on their TEST split, written as a table (Markdown,
// CSV, JSON) and a plot (PNG) into one folder, rewritten after every run so a cancelled study
// keeps what it finished.
//   leave-one-out  one run per calibration object, that object left out of paired training:
//                  P+/P- under contact and in free space on it (goal: contact <= 0.7 x, free
//                  never worse)
//   unseen         one run with the named objects in no calibration set (evaluated only),
//                  the same figures per object
//   labour         one run per number of paired demos (spread evenly over the calibration
//                  objects): P+/P- under contact averaged over the objects (goal: 0.5 x)
// Every run has its own seed (study_run_seed), so its train / validation / test grasps and its
// exoskeleton units are disjoint from every other run's, of this study and of the others.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

enum class StudyKind : std::uint8_t { LeaveOneOut = 1, Unseen, Labour };
std::string study_name(StudyKind kind);  // "leave-one-out", "unseen", "labour"
std::optional<StudyKind> study_from_name(std::string_view name);

// The goals of issue 14 the rows are checked against (P+/P- RMSE ratios).
inline constexpr double kLeftOutContactGoal = 0.7;  // each left-out or unseen object
inline constexpr double kLabourContactGoal = 0.5;   // averaged over the calibration objects

struct StudyOptions {
  StudyKind kind = StudyKind::LeaveOneOut;
  std::string scale = "tiny";  // recorded with the results
  CalibrationOptions base;     // each run's options; seed, unseen objects and training grasps
                               // are set per run
  std::uint64_t seed = 1;      // the study's; each run's comes from study_run_seed
  // leave-one-out: the objects to leave out, one run each (empty: every calibration object);
  // unseen: the objects to keep out of training (required).
  std::vector<std::string> objects;
  std::vector<std::size_t> demos;  // labour: paired demos per run (multiples of the objects)
  std::string rig = "sim";
};

// One line of the table: a mapping pair's figures on one object (or the objects' mean) of one
// run, on the run's test split.
struct StudyRow {
  std::string run;     // the run's label ("rubber_ball", "25 demos")
  std::string object;  // a catalog object, or kObjectsMean
  std::string split = "test";
  std::size_t paired_demos = 0;
  std::uint64_t run_seed = 0;
  double p_minus_contact_rad = 0.0, p_plus_contact_rad = 0.0;
  double p_minus_free_rad = 0.0, p_plus_free_rad = 0.0;
  double goal_contact_ratio = 0.0;
  bool free_must_not_worsen = false;  // the left-out goal: P+ free <= P- free
  double contact_ratio() const { return p_plus_contact_rad / p_minus_contact_rad; }
  double free_ratio() const { return p_plus_free_rad / p_minus_free_rad; }
  bool goal_met() const;
};
inline constexpr std::string_view kObjectsMean = "calibration objects (mean)";

// One planned calibration run of a study.
struct StudyRun {
  std::string label;
  CalibrationOptions options;
  std::vector<std::string> scored_objects;  // the rows it gives (empty: the objects' mean)
};

struct StudyResult {
  StudyOptions options;
  std::vector<StudyRun> plan;
  std::vector<StudyRow> rows;
  std::vector<nlohmann::json> run_reports;  // to_json(CalibrationReport) of each finished run
  bool cancelled = false;
  double wall_s = 0.0;
};

// Run `index` of study `kind` with study seed `seed`: its own seed, no other run's.
std::uint64_t study_run_seed(std::uint64_t seed, StudyKind kind, std::size_t index);

// The runs a study makes. ConfigError naming the bad argument: an object the sim does not know
// (with the known ones listed), an unseen study without objects, demos that are not a positive
// multiple of the calibration objects, a flag that the study does not take.
std::vector<StudyRun> plan_study(const StudyOptions& options);

// Progress: which run (0-based, of `runs`) and its own calibration events.
using StudyProgressFn = std::function<void(std::size_t run, std::size_t runs,
                                           const std::string& label, const CalibrationProgress&)>;

// Runs the plan into `catalog`, calling `after_run` with the results so far after each finished
// run (the CLI writes the folder there). Stops at the cancel flag (cancelled = true; finished
// runs are kept). Throws what plan_study and the runs throw.
StudyResult run_calibration_study(const DataRoot& root, Catalog& catalog,
                                  const StudyOptions& options, const StudyProgressFn& progress = {},
                                  const std::function<void(const StudyResult&)>& after_run = {},
                                  const CancelToken& cancel = {});

// <out>/study.md, study.csv, study.json, study.png and runs/<n>-<label>.json. IoError naming
// the file that could not be written.
void write_study_outputs(const StudyResult& result, const std::filesystem::path& out);
nlohmann::json to_json(const StudyResult& result);

}  // namespace seedumi
