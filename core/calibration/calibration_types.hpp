#pragma once
// The plain types of the calibration pipeline (paper §4, M.1 + M.2), shared by the pipeline
// (app/pipelines/calibration), the command line and the studio's wizard: the options that shape
// a run, the report it produces, the one progress event every stage emits. Objects are named as
// the catalog names them ("rigid_block", "rubber_ball", ...), never by a driver's enum, so a
// view can show them without knowing the simulated rig.
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/history.hpp"
#include "core/mapping/metrics.hpp"
#include "core/mapping/polynomial_baseline.hpp"

namespace seedumi {

enum class CalibrationScale : std::uint8_t { Tiny = 1, Quick, Paper };
// "tiny", "quick", "paper".
std::string scale_name(CalibrationScale scale);
std::optional<CalibrationScale> scale_from_name(std::string_view name);

// Whether a joint-local net also sees the whole-hand pose (learn::MlpShape::context_width): f the
// 20 current encoders, g the 20 commands. f_θ0 keeps it frozen at zero (babbling); g and Eq. 1
// learn it from whole-hand data.
enum class PoseContext : std::uint8_t { None = 1, Pose };

// The three disjoint sets of grasps of a run: M.2 trains on Train, every setting and the verdict
// are judged on Validation, and Test is scored once, at the end, for the report only.
enum class DataSplit : std::uint8_t { Train = 1, Validation, Test };
std::string split_name(DataSplit split);  // "train", "validation", "test"

// Grasp seeds [first, first + count).
struct SeedRange {
  std::uint64_t first = 0;
  std::uint64_t count = 0;
  std::uint64_t end() const { return first + count; }
  bool overlaps(const SeedRange& other) const {
    return count > 0 && other.count > 0 && first < other.end() && other.first < end();
  }
};
// Each split of a run owns kSplitSeedSpan seeds, and a run with seed s owns the 3 spans from
// s * 3 * kSplitSeedSpan: no split of one run shares a grasp with another split, nor with any
// split of a run of another seed (the studies give every run its own seed).
inline constexpr std::uint64_t kSplitSeedSpan = 100000;
struct SeedSplits {
  SeedRange train, validation, test;
};

struct CalibrationOptions {
  double babbling_s = 200.0;                  // default.json sweeps every joint once in ~190 s
  std::size_t train_grasps_per_object = 3;    // paired episodes per object for M.2
  std::size_t heldout_grasps_per_object = 2;  // validation episodes per object (verdict, rounds)
  std::size_t test_grasps_per_object = 2;     // test episodes per object, scored once at the end
  std::size_t history_length = 4;             // K
  // Longer-memory history features (docs/LEARNING.md "Longer memory"); Off: M.1's features.
  HistoryMemory history_memory = HistoryMemory::Off;
  // f: one net per joint (shared weights) by default; see learn::MlpLayout for why.
  learn::MlpLayout f_layout = learn::MlpLayout::JointLocal;
  learn::MlpLayout g_layout = learn::MlpLayout::JointLocal;
  // Measured (docs/RESULTS.md, quick scale, seeds 1 and 2): the pose in f and g takes P+ contact
  // from 0.54x to 0.44x / 0.42x of P−; in f alone 0.42x / 0.52x (better in free space).
  PoseContext f_context = PoseContext::Pose;
  PoseContext g_context = PoseContext::Pose;
  std::vector<std::size_t> f_hidden{64, 64};
  std::vector<std::size_t> g_hidden{64, 64};
  std::size_t f_epochs = 30;
  std::size_t g_epochs = 30;
  std::size_t finetune_epochs = 10;
  double finetune_beta = 0.1;     // Eq. 1 β: pull toward the replayed commands
  double finetune_lambda = 0.01;  // Eq. 1 λ: temporal smoothness of the command
  double finetune_learning_rate = 1e-4;
  std::size_t babbling_stride = 10;  // keep one babbling row in N for training (1 kHz is redundant)
  // Keep one paired-replay row in N for g_φ: at paper scale g would otherwise refit on ~1M rows
  // per round. Eq. 1 always uses every row.
  std::size_t forward_model_stride = 1;
  int polynomial_degree = 3;
  std::uint64_t seed = 1;
  // The exoskeleton units of this run, each drawn within the rig's manufacturing tolerances
  // (core/exo/exo_unit.hpp) from its seed; absent: derived from `seed` (exo_unit_seeds), so
  // every run of a study wears other units. The report records the seeds used.
  std::optional<std::uint64_t> human_exo_seed{};
  std::optional<std::uint64_t> robot_exo_seed{};
  // M.2 replay-and-refine rounds: each replays the demonstrations through the current mapping,
  // refits g on all replays so far and fine-tunes again (paper §4: "one more round on request").
  std::size_t refine_rounds = 1;
  // Calibration objects (catalog names) left out of paired training and only evaluated: how P+
  // does on a new object.
  std::vector<std::string> unseen_objects;
};
CalibrationOptions calibration_options(CalibrationScale scale);

// The run's grasp seeds per split for `object_count` objects (the train range counts every
// object, unseen ones too, so leaving one out does not move the others' seeds). ConfigError
// when a split needs more than kSplitSeedSpan seeds or the seed is too large for its spans.
SeedSplits seed_splits(const CalibrationOptions& options, std::size_t object_count);

// The units a run wears when the options name none: human 2s - 1, robot 2s (seed 1 wears the
// rig's default units 1 and 2).
struct ExoUnitSeeds {
  std::uint64_t human = 1, robot = 2;
};
ExoUnitSeeds exo_unit_seeds(const CalibrationOptions& options);

struct MappingEvaluation {
  // "p_minus", "p_plus", "polynomial" and the baselines "robot_unit_inverse" (sim oracle),
  // "p_minus_offset", "polynomial_paired" (docs/MAPPING.md "Baselines")
  std::string name;
  TrackingMetrics overall;
  std::map<std::string, TrackingMetrics> per_object;  // catalog object name -> metrics
};

struct RoundReport {
  std::size_t round = 0;  // 1-based
  double g_val_loss = 0.0;
  std::vector<double> finetune_loss;        // Eq. 1 total per epoch
  std::optional<MappingEvaluation> p_plus;  // the mapping after this round, held-out grasps
  std::vector<double> g_loss;               // g_φ validation loss per epoch
};

struct CalibrationReport {
  CalibrationOptions options;
  std::size_t babbling_samples = 0;
  std::size_t paired_rows = 0;
  std::vector<std::uint64_t> train_seeds;    // grasp seeds used for M.2 training
  std::vector<std::uint64_t> heldout_seeds;  // grasp seeds of the validation split
  std::vector<std::uint64_t> test_seeds;     // grasp seeds of the test split
  SeedSplits splits;                         // the ranges they were drawn from
  ExoUnitSeeds exo_units;                    // the exoskeleton units the run wore
  std::vector<std::string> objects;          // catalog names, in the order they were grasped
  // The catalog episodes behind the figures (the one-shot pipeline records every one of them).
  std::vector<std::string> babbling_uids;
  std::vector<std::string> train_episode_uids;    // human_demo, paired training
  std::vector<std::string> heldout_episode_uids;  // human_demo, validation split
  std::vector<std::string> test_episode_uids;     // human_demo, test split
  std::vector<std::string> replay_uids;           // robot_replay of the training demos, all rounds
  double f0_val_loss = 0.0;                       // normalised units
  std::vector<double> f0_loss;                    // f_θ0 validation loss per epoch
  double g_val_loss = 0.0;
  // On the validation split (the verdict's figures): p_minus, p_plus, polynomial, the baselines.
  std::vector<MappingEvaluation> mappings;
  // The same mappings on the test split, scored once after everything was chosen.
  std::vector<MappingEvaluation> test_mappings;
  std::string contact_source;           // how the evaluation told contact from free space
  HoldRule hold_rule;                   // and hold from moving
  JointVector free_space_offset_rad{};  // the p_minus_offset baseline's offset
  std::vector<RoundReport> rounds;
  // The fitted mappings (absent when cancelled before they existed).
  std::optional<learn::MlpRegressor> f0_model;
  std::optional<learn::MlpRegressor> f_plus_model;
  std::optional<PolynomialBaseline> polynomial_model;
  bool cancelled = false;
  double wall_s = 0.0;
};

// The report's evaluation of one mapping ("p_minus", "p_plus", "polynomial") on a split
// (Validation or Test); nullptr when the evaluate stage has not scored it.
const MappingEvaluation* find_evaluation(const CalibrationReport& report, std::string_view name,
                                         DataSplit split = DataSplit::Validation);

enum class CalibrationStage : std::uint8_t {
  Babbling = 1,     // M.1 motor babbling on the robot
  Recording,        // a run written to the catalog as an episode
  FitMapping,       // f_θ0 (and the polynomial baseline) on babbling
  Demonstrations,   // human grasps per calibration object (training and held-out)
  PairedReplay,     // the training grasps replayed on the robot through the current mapping
  FitForwardModel,  // g_φ on every replay so far (+ babbling)
  FineTune,         // Eq. 1
  Evaluate,         // P−, P+ and the polynomial replayed for the held-out grasps
};
// "babbling", "recording", "fit_f0", "demonstrate", "paired_replay", "fit_g", "finetune",
// "evaluate".
std::string stage_name(CalibrationStage stage);

// The latest babbling tick, for live traces.
struct CalibrationSample {
  JointVector command_rad{};
  JointVector encoder_rad{};
};

// The one progress event of every calibration stage, in memory or over the catalog. done/total
// count `unit`: ticks (babbling), rows (recording), epochs (fits, fine-tuning) or episodes
// (demonstrations, replays, evaluation).
struct CalibrationProgress {
  CalibrationStage stage = CalibrationStage::Babbling;
  std::size_t round = 0;  // M.2 round (1-based) for replay, g and fine-tuning; 0 otherwise
  std::size_t done = 0;
  std::size_t total = 0;
  std::string unit;
  std::optional<double> train_loss;  // fits: per epoch; fine-tuning: Eq. 1 total
  std::optional<double> val_loss;    // fits: validation; fine-tuning: the forward term
  std::string detail;                // object, mapping or episode name
  std::optional<CalibrationSample> sample;
};
using CalibrationProgressFn = std::function<void(const CalibrationProgress&)>;

// The pipeline's stages as a caller orders them: `calibrate all` runs all of them (RefineRound
// once per round), the wizard one page at a time ("one more round" is another RefineRound).
enum class CalibrationStep : std::uint8_t {
  Babble = 1,
  FitInitial,
  Demonstrate,
  RefineRound,
  Evaluate
};
// The text form of an event, as the command line prints it.
std::string describe(const CalibrationProgress& p);

// The options that shaped a run (the report's "options"; report.json and the catalog's metrics
// keep them too).
nlohmann::json to_json(const CalibrationOptions& options);
nlohmann::json to_json(const CalibrationReport& report);

}  // namespace seedumi
