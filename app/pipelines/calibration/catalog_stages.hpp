#pragma once
// The calibration pipeline one stage at a time over RECORDED episodes of the catalog, so a lab
// can run them one by one (paper §4): babble (M.1 motor babbling recorded as a babbling
// episode) -> fit (f_θ0 and the polynomial from babbling episodes) -> paired replay of human
// demos (paired_replay_catalog.hpp) -> finetune (g_φ and Eq. 1 from those replays) ->
// evaluate (held-out human episodes replayed through each mapping, encoder-tracking errors).
// Each stage reports progress and stops at a set cancel flag; nothing it already recorded is
// lost, and nothing half-done is registered as complete.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/calibration/calibration_types.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/learn/mapping_finetune.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/babbling_protocol.hpp"
#include "core/mapping/metrics.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "core/safety/command_guard.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

// One event of a catalog stage (round 0: a staged command is one round; the one-shot pipeline
// numbers its M.2 rounds from 1).
inline CalibrationProgress stage_event(CalibrationStage stage, std::size_t done, std::size_t total,
                                       std::string unit, std::string detail = {},
                                       std::optional<double> val_loss = std::nullopt,
                                       std::size_t round = 0) {
  CalibrationProgress p;
  p.stage = stage;
  p.round = round;
  p.done = done;
  p.total = total;
  p.unit = std::move(unit);
  p.detail = std::move(detail);
  p.val_loss = val_loss;
  return p;
}

// Every stage reports the pipeline's one progress event and stops at the one cancel token.
struct StageControl {
  CalibrationProgressFn progress;
  CancelToken cancel;
  bool cancelled() const { return cancel.cancelled(); }
  void report(CalibrationProgress p) const {
    if (progress) progress(p);
  }
};

// ---- babble ------------------------------------------------------------------------------

struct BabbleStageOptions {
  std::string rig = "sim";
  std::optional<double> duration_s;  // absent: the protocol's length (~200 s, every joint once)
  std::optional<std::uint64_t> seed;
  std::filesystem::path protocol;  // empty: resources/babbling/default.json
  CommandGuardConfig guard;
  // Also report the latest tick every simulated second (CalibrationProgress::sample, done in
  // ms): the wizard draws command vs encoder live.
  bool live_samples = false;
  std::optional<std::uint64_t> robot_exo_seed{};  // the unit the robot wears (absent: the default)
};

struct BabbleStageResult {
  std::string episode_uid;  // empty when cancelled before anything was recorded
  std::string session_uid;
  EpisodeStatus status = EpisodeStatus::Complete;
  std::filesystem::path folder;
  std::size_t samples = 0;
  double duration_s = 0.0;
  bool cancelled = false;
  GuardStatus guard;
  JointCoverage coverage;
};

// Runs the protocol on the sim robot through the command guard, then records it as a babbling
// episode (complete) in a session of its own. Cancelled while babbling: nothing is recorded;
// while writing: the partial episode is kept as recovered, noted, in the bin. Throws
// DegenerateRunError when a joint never moved (nothing recorded), ConfigError for a bad rig.
BabbleStageResult babble_to_catalog(const DataRoot& root, Catalog& catalog,
                                    const BabbleStageOptions& options,
                                    const StageControl& control = {});

// ---- fit -----------------------------------------------------------------------------------

struct FitStageOptions {
  std::string rig = "sim";
  std::vector<std::string> babbling_uids;
  std::size_t history_length_k = 4;
  HistoryMemory history_memory = HistoryMemory::Off;
  std::size_t epochs = 30;
  std::vector<std::size_t> hidden{64, 64};
  learn::MlpLayout layout = learn::MlpLayout::JointLocal;
  // As `calibrate all`: the pose context is there but frozen at zero while fitting on babbling
  // (it sweeps one joint at a time); Eq. 1 learns it from whole-hand replays.
  PoseContext context = PoseContext::Pose;
  std::size_t stride = 10;  // keep one babbling row in N (1 kHz is redundant)
  int polynomial_degree = 3;
  std::uint64_t seed = 1;
  std::size_t min_rows = 500;  // fewer training rows than this: refused
};

struct FitStageResult {
  MappingRecord mapping;  // empty uid when cancelled (or not stored)
  std::filesystem::path folder;
  std::size_t rows = 0;
  double val_loss = 0.0;
  std::vector<double> val_loss_history;  // per epoch
  std::size_t epochs_run = 0;
  bool cancelled = false;
  std::optional<learn::MlpRegressor> model;      // f_θ0 (absent when cancelled)
  std::optional<PolynomialBaseline> polynomial;  // the baseline of the same rows
};

// The fit without storing: f_θ0 and the polynomial in memory (mapping stays empty). The same
// checks and ConfigErrors as fit_from_babbling.
FitStageResult fit_initial_models(const DataRoot& root, const Catalog& catalog,
                                  const FitStageOptions& options, const StageControl& control = {});

// f_θ0 (joint-local MLP on e ⊕ h -> q) and the polynomial from the babbling episodes' recorded
// robot_encoders and robot_commands, stored as a "p_minus" mapping. ConfigError naming the uid
// for an unknown episode, one that is not a finished babbling episode, or too few rows.
FitStageResult fit_from_babbling(const DataRoot& root, Catalog& catalog,
                                 const FitStageOptions& options, const StageControl& control = {});

// ---- finetune ----------------------------------------------------------------------------

// How g_φ and Eq. 1 are trained (the finetune stage's and the one-shot pipeline's rounds).
struct FinetuneTraining {
  double beta = 0.1;
  double lambda = 0.01;
  double learning_rate = 1e-4;
  std::size_t epochs = 10;
  std::size_t g_epochs = 30;
  std::vector<std::size_t> g_hidden{64, 64};
  learn::MlpLayout g_layout = learn::MlpLayout::JointLocal;
  PoseContext g_context = PoseContext::Pose;  // as `calibrate all` (docs/RESULTS.md)
  std::uint64_t seed = 1;                     // Eq. 1
  std::uint64_t g_seed = 2;                   // g_φ
  std::size_t round = 0;  // reported in the progress events (0: a staged command)
};

struct FinetuneStageOptions {
  std::string mapping_uid;                 // f to start from (in the catalog)
  std::vector<std::string> babbling_uids;  // extra g_φ rows (optional)
  double beta = 0.1;
  double lambda = 0.01;
  double learning_rate = 1e-4;
  std::size_t epochs = 10;
  std::size_t g_epochs = 30;
  std::vector<std::size_t> g_hidden{64, 64};
  PoseContext g_context = PoseContext::Pose;  // as `calibrate all` (docs/RESULTS.md)
  std::size_t babbling_stride = 10;
  std::uint64_t seed = 1;
};

// D_map (Eq. 1's rows) and g_φ's rows [q_r | h_h] -> e_r of recorded paired replays.
struct PairedReplayRows {
  learn::FineTuneData ft;
  learn::Matrix gx, gy;
  std::vector<std::string> replay_uids;  // those that gave rows, in order
  std::vector<std::string> human_uids;   // their sources
};
// Each uid must be a complete robot_replay linked to a finished human_demo (ConfigError
// otherwise); replays without rows are left out. g rows: one in `g_stride`.
PairedReplayRows read_paired_replays(const DataRoot& root, const Catalog& catalog,
                                     const std::vector<std::string>& replay_uids, std::size_t k,
                                     std::size_t g_stride = 1,
                                     HistoryMemory memory = HistoryMemory::Off);
// g_φ rows of babbling episodes ([q | h] -> e, one in `stride`) appended to gx, gy.
void append_babbling_forward_rows(const DataRoot& root, const Catalog& catalog,
                                  const std::vector<std::string>& babbling_uids, std::size_t k,
                                  std::size_t stride, learn::Matrix& gx, learn::Matrix& gy,
                                  HistoryMemory memory = HistoryMemory::Off);

struct FinetunedModels {
  learn::MlpRegressor f_plus;
  double g_val_loss = 0.0;
  std::vector<double> g_loss;         // g_φ validation loss per epoch
  std::vector<double> finetune_loss;  // Eq. 1 total per epoch
};
// g_φ on (gx, gy), then Eq. 1 from f over ft. nullopt when cancelled.
std::optional<FinetunedModels> finetune_models(const learn::MlpRegressor& f,
                                               const learn::FineTuneData& ft,
                                               const learn::Matrix& gx, const learn::Matrix& gy,
                                               const FinetuneTraining& training,
                                               const StageControl& control = {});

struct FinetuneStageResult {
  MappingRecord mapping;  // empty uid when cancelled
  std::filesystem::path folder;
  std::vector<std::string> replay_uids;
  std::vector<std::string> human_uids;
  std::size_t paired_rows = 0;
  double g_val_loss = 0.0;
  std::vector<double> finetune_loss;  // Eq. 1 total per epoch
  bool cancelled = false;
};

// The complete robot_replay episodes driven by the mapping (episodes.mapping_uid) and their
// human sources -> D_map -> g_φ on [q_r | h_h] -> e_r (+ babbling rows) -> Eq. 1 -> a "p_plus"
// mapping whose parent is the given one. ConfigError when the mapping is unknown or has no
// complete replays, or a babbling uid is bad.
FinetuneStageResult finetune_from_replays(const DataRoot& root, Catalog& catalog,
                                          const FinetuneStageOptions& options,
                                          const StageControl& control = {});

// ---- evaluate ----------------------------------------------------------------------------

// Evaluate splits every mapping's rows into free space and contact by a rule that does not
// depend on the mapping being scored (docs/MAPPING.md "Scoring"): the human side's ground truth
// where the demo carries it, below; else the robot effort rule on the first mapping's replay.
//
// A human_demo header extra: the operator's (human hand's) contact as "start-end,start-end" ms
// intervals on the episode's clock (0 at its first human_encoders sample, end exclusive). The sim
// operator's demos carry it (record_sim_demos, from the sim human's ContactState).
inline constexpr std::string_view kOperatorContactExtra = "sim_operator_contact_ms";
// The demo's intervals in seconds, or nullopt when it carries none; FormatError for a bad one.
std::optional<std::vector<std::pair<double, double>>> human_contact_intervals_s(
    const std::filesystem::path& human_episode_file);
// One flag per time: inside some [start, end) interval (half a 1 kHz sample of slack).
std::vector<std::uint8_t> contact_in_intervals(
    const std::vector<double>& t_s, const std::vector<std::pair<double, double>>& intervals_s);
// The fallback: a robot sample is in contact when some joint's |effort| exceeds this fraction
// of its effort limit (why: docs/LEARNING.md "Stages one by one").
inline constexpr double kContactEffortFraction = 0.5;
// The rule on one joint-state sample of the sim robot (its effort limits: sim_params.hpp).
bool effort_says_contact(const JointVector& effort_nm, double fraction = kContactEffortFraction);

struct EvaluateStageOptions {
  std::string rig = "sim";
  std::vector<std::string> mapping_uids;
  std::string polynomial_of;  // a mapping uid whose polynomial.json is evaluated too (optional)
  std::vector<std::string> human_uids;
  double contact_effort_fraction = kContactEffortFraction;  // the fallback rule only
  HoldRule hold;                                  // the hold phase, from the human encoders
  std::optional<std::uint64_t> robot_exo_seed{};  // the unit the robot wears (absent: the default)
};

struct MappingScore {
  std::string name;         // the mapping uid, or "<uid>.polynomial"
  std::string mapping_uid;  // the catalog row it comes from
  std::vector<std::string> replay_uids;
  std::size_t rows = 0;
  std::size_t contact_rows = 0;
  std::size_t hold_rows = 0;
  TrackingMetrics metrics;
  std::map<std::string, TrackingMetrics> per_object;  // by the human episodes' catalog object
};

struct EvaluateStageResult {
  std::vector<MappingScore> scores;
  std::string contact_source;  // how free space and contact were told apart
  HoldRule hold_rule;          // how hold and moving were told apart
  // evaluate_mappings: one per scored P+ whose parent (P−) was scored too (mapping_verdict.hpp).
  struct Verdict {
    std::string p_plus, p_minus;  // the scores' names
    MappingVerdict verdict;
  };
  std::vector<Verdict> verdicts;
  bool cancelled = false;
  std::string error;  // non-empty: a replay batch stopped here (scores so far are kept)
};

// Replays every human episode through every mapping (recording linked robot_replay episodes),
// pairs them and scores encoder tracking overall, free space and contact, per joint.
EvaluateStageResult evaluate_mappings(const DataRoot& root, Catalog& catalog,
                                      const EvaluateStageOptions& options,
                                      const StageControl& control = {});

// A loaded mapping to score, named in the result and on its replays.
struct MappingToScore {
  std::string name;
  std::string mapping_uid;
  ReplayMapping* mapping = nullptr;
};
// The replay-and-score loop of evaluate_mappings over mappings already loaded (the one-shot
// pipeline's in-progress models). Progress: one Evaluate event per replayed episode, detail
// "<name> <object>".
EvaluateStageResult score_mappings(const DataRoot& root, Catalog& catalog,
                                   const std::vector<std::string>& human_uids,
                                   const std::vector<MappingToScore>& mappings,
                                   const EvaluateStageOptions& options,
                                   const StageControl& control = {});

nlohmann::json to_json(const EvaluateStageResult& result);
nlohmann::json per_object_json(const std::map<std::string, TrackingMetrics>& per_object);

// ---- paired baselines ----------------------------------------------------------------------

// Baselines beside P- and the polynomial, from the training split's paired replays only:
//   p_minus_offset     P- plus, per joint, the mean of q_r - f0(e_r ⊕ h_r) over the paired
//                      FREE-SPACE rows (the human side's ground truth): the inverse-model error
//                      of f0 that is left on this robot in free space;
//   polynomial_paired  the per-joint polynomial refitted on every paired row, e_r -> q_r (the
//                      robot's inverse as the replays measured it, contact rows included).
struct PairedBaselines {
  JointVector free_space_offset_rad{};
  std::optional<PolynomialBaseline> polynomial;
  std::size_t rows = 0, free_rows = 0;
  std::vector<std::string> replay_uids;  // those that gave rows
};
// ConfigError naming what is wrong: no replays, a uid that is not a complete replay with a human
// source, a demo without the human ground truth, a joint with no free-space row.
PairedBaselines fit_paired_baselines(const DataRoot& root, const Catalog& catalog,
                                     const std::vector<std::string>& train_replay_uids,
                                     const learn::MlpRegressor& f0, std::size_t k,
                                     int polynomial_degree,
                                     HistoryMemory memory = HistoryMemory::Off);

// ---- demonstrations ------------------------------------------------------------------------

// One grasp of the simulated operator, recorded as a human_demo episode.
struct SimDemoRequest {
  std::string object;  // a calibration object, as the catalog names it
  std::uint64_t seed = 0;
  std::string role;  // in the episode's notes ("training", "validation", "test")
};

struct SimDemoBatch {
  std::string session_uid;
  std::vector<std::string> episode_uids;  // complete ones, in request order
  bool cancelled = false;
};

// The sim human grasps each object (drivers/sim/sim_human.hpp, its 1 kHz exoskeleton encoders)
// and each grasp is recorded as a complete human_demo episode of one session; a cancel stops
// between grasps, so no partial episode is left. ConfigError for an unknown object or rig.
// `human_exo_seed`: the unit the operator wears (absent: the rig's default), in each header.
SimDemoBatch record_sim_demos(const DataRoot& root, Catalog& catalog,
                              const std::vector<SimDemoRequest>& requests,
                              const std::string& rig = "sim", const StageControl& control = {},
                              std::optional<std::uint64_t> human_exo_seed = std::nullopt);

}  // namespace seedumi
