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

struct CalibrationOptions {
  double babbling_s = 200.0;                  // default.json sweeps every joint once in ~190 s
  std::size_t train_grasps_per_object = 3;    // paired episodes per object for M.2
  std::size_t heldout_grasps_per_object = 2;  // evaluation episodes per object (other seeds)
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
  std::uint64_t heldout_seed_offset = 100000;  // held-out grasp seeds start here
  // M.2 replay-and-refine rounds: each replays the demonstrations through the current mapping,
  // refits g on all replays so far and fine-tunes again (paper §4: "one more round on request").
  std::size_t refine_rounds = 1;
  // Calibration objects (catalog names) left out of paired training and only evaluated: how P+
  // does on a new object.
  std::vector<std::string> unseen_objects;
};
CalibrationOptions calibration_options(CalibrationScale scale);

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
  std::vector<std::uint64_t> heldout_seeds;  // grasp seeds used for evaluation
  std::vector<std::string> objects;          // catalog names, in the order they were grasped
  // The catalog episodes behind the figures (the one-shot pipeline records every one of them).
  std::vector<std::string> babbling_uids;
  std::vector<std::string> train_episode_uids;    // human_demo, paired training
  std::vector<std::string> heldout_episode_uids;  // human_demo, evaluation only
  std::vector<std::string> replay_uids;           // robot_replay of the training demos, all rounds
  double f0_val_loss = 0.0;                       // normalised units
  std::vector<double> f0_loss;                    // f_θ0 validation loss per epoch
  double g_val_loss = 0.0;
  std::vector<MappingEvaluation> mappings;  // p_minus, p_plus, polynomial, the baselines
  std::string contact_source;               // how the evaluation told contact from free space
  HoldRule hold_rule;                       // and hold from moving
  JointVector free_space_offset_rad{};      // the p_minus_offset baseline's offset
  std::vector<RoundReport> rounds;
  // The fitted mappings (absent when cancelled before they existed).
  std::optional<learn::MlpRegressor> f0_model;
  std::optional<learn::MlpRegressor> f_plus_model;
  std::optional<PolynomialBaseline> polynomial_model;
  bool cancelled = false;
  double wall_s = 0.0;
};

// The report's evaluation of one mapping ("p_minus", "p_plus", "polynomial"); nullptr when the
// evaluate stage has not scored it.
const MappingEvaluation* find_evaluation(const CalibrationReport& report, std::string_view name);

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
