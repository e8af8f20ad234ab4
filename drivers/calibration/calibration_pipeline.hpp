#pragma once
// The end-to-end calibration pipeline on the offline sim rig (paper §4, M.1 + M.2):
// babbling -> f_θ0 (MLP on e_t ⊕ h_t) and the per-joint polynomial baseline -> human grasps per
// calibration object -> paired replay through f_θ0 -> forward model g_φ: (q, h) -> e_robot ->
// Eq. 1 fine-tuning -> P− / P+ / polynomial judged on held-out grasps (other seeds) by
// encoder-tracking RMSE, split free space / contact from the sim's ground truth.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/metrics.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {

enum class CalibrationScale : std::uint8_t { Tiny, Quick, Paper };

// Whether a joint-local net also sees the whole-hand pose (learn::MlpShape::context_width): f the
// 20 current encoders, g the 20 commands. f_θ0 keeps it frozen at zero (babbling); g and Eq. 1
// learn it from whole-hand data.
enum class PoseContext : std::uint8_t { None, Pose };

struct CalibrationOptions {
  double babbling_s = 200.0;                  // default.json sweeps every joint once in ~190 s
  std::size_t train_grasps_per_object = 3;    // paired episodes per object for M.2
  std::size_t heldout_grasps_per_object = 2;  // evaluation episodes per object (other seeds)
  std::size_t history_length = 4;             // K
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
  // Objects left out of paired training and only evaluated: how P+ does on a new object.
  std::vector<SimObject> unseen_objects;
};
CalibrationOptions calibration_options(CalibrationScale scale);

struct MappingEvaluation {
  std::string name;  // "p_minus", "p_plus", "polynomial"
  TrackingMetrics overall;
  std::map<std::string, TrackingMetrics> per_object;  // object_name -> metrics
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
  std::vector<std::string> objects;
  double f0_val_loss = 0.0;     // normalised units
  std::vector<double> f0_loss;  // f_θ0 validation loss per epoch
  double g_val_loss = 0.0;
  std::vector<MappingEvaluation> mappings;  // p_minus, p_plus, polynomial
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
  Babbling,         // M.1 motor babbling on the robot
  FitMapping,       // f_θ0 (and the polynomial baseline) on babbling
  Demonstrations,   // human grasps per calibration object (training and held-out)
  PairedReplay,     // the training grasps replayed on the robot through the current mapping
  FitForwardModel,  // g_φ on every replay so far (+ babbling)
  FineTune,         // Eq. 1
  Evaluate,         // P−, P+ and the polynomial replayed for the held-out grasps
};
// "babbling", "fit_f0", "demonstrate", "paired_replay", "fit_g", "finetune", "evaluate".
std::string stage_name(CalibrationStage stage);

// One progress event. done/total count samples (babbling), epochs (fits, fine-tuning) or
// episodes (demonstrations, replays, evaluation).
struct CalibrationProgress {
  CalibrationStage stage = CalibrationStage::Babbling;
  std::size_t round = 0;  // M.2 round (1-based) for replay, g and fine-tuning; 0 otherwise
  std::size_t done = 0;
  std::size_t total = 0;
  double train_loss = std::numeric_limits<double>::quiet_NaN();  // fits: per epoch;
  double val_loss = std::numeric_limits<double>::quiet_NaN();    // fine-tuning: Eq. 1 total
  std::string detail;                                            // object or mapping name
  // Babbling: the latest tick, for live traces (valid when has_sample).
  bool has_sample = false;
  JointVector command_rad{};
  JointVector encoder_rad{};
};
using CalibrationProgressFn = std::function<void(const CalibrationProgress&)>;
// The text form of an event, as the command line prints it.
std::string describe(const CalibrationProgress& p);

enum class StageResult : std::uint8_t { Done, Cancelled };

// The pipeline one stage at a time, for the studio's wizard and for run_calibration: babble →
// fit_initial → demonstrate → refine_round (as often as wanted) → evaluate. Each stage may be
// cancelled (its partial result is dropped and it can be run again); calling one before the
// stages it needs is a ConfigError that says which comes first. One thread at a time.
class CalibrationSession {
 public:
  explicit CalibrationSession(CalibrationOptions options);  // ConfigError for bad options
  ~CalibrationSession();
  CalibrationSession(const CalibrationSession&) = delete;
  CalibrationSession& operator=(const CalibrationSession&) = delete;

  // DegenerateRunError when babbling left a joint unmoved.
  StageResult babble(const CalibrationProgressFn& progress = {},
                     const std::atomic<bool>* cancel = nullptr);
  StageResult fit_initial(const CalibrationProgressFn& progress = {},
                          const std::atomic<bool>* cancel = nullptr);
  StageResult demonstrate(const CalibrationProgressFn& progress = {},
                          const std::atomic<bool>* cancel = nullptr);
  // One M.2 round: paired replay through the current mapping, g_φ, Eq. 1. Every round after the
  // first is preceded by scoring the current P+ on the held-out grasps (report().rounds).
  StageResult refine_round(const CalibrationProgressFn& progress = {},
                           const std::atomic<bool>* cancel = nullptr);
  StageResult evaluate(const CalibrationProgressFn& progress = {},
                       const std::atomic<bool>* cancel = nullptr);

  std::size_t rounds_done() const;
  const CalibrationOptions& options() const;
  const CalibrationReport& report() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// All stages with options.refine_rounds rounds. Throws ConfigError for bad options;
// DegenerateRunError when babbling left a joint unmoved. A set cancel flag stops within the
// current stage; the report says cancelled.
CalibrationReport run_calibration(const CalibrationOptions& options,
                                  const CalibrationProgressFn& progress = {},
                                  const std::atomic<bool>* cancel = nullptr);

// The options that shaped a run (the report's "options"; calibration.json and the catalog's
// metrics keep them too).
nlohmann::json to_json(const CalibrationOptions& options);
nlohmann::json to_json(const CalibrationReport& report);

}  // namespace seedumi
