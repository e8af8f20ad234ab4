// The one calibration pipeline over the catalog (see catalog_calibration.hpp).
#include "app/pipelines/calibration/catalog_calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "app/pipelines/calibration/catalog_stages.hpp"
#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {
namespace {

using learn::Matrix;
using learn::MlpRegressor;

bool is_unseen(const CalibrationOptions& o, SimObject object) {
  return std::find(o.unseen_objects.begin(), o.unseen_objects.end(), object_name(object)) !=
         o.unseen_objects.end();
}

// Every object the run records validation and test grasps of: the calibration objects, then
// any unseen object that is in no calibration set (a data-file object such as the handle),
// evaluated only. Its size sizes the splits.
std::vector<SimObject> evaluated_objects(const CalibrationOptions& o) {
  std::vector<SimObject> all(kCalibrationObjects.begin(), kCalibrationObjects.end());
  for (const std::string& name : o.unseen_objects) {
    const std::optional<SimObject> object = object_from_name(name);
    if (object && std::find(all.begin(), all.end(), *object) == all.end()) all.push_back(*object);
  }
  return all;
}

void validate(const CalibrationOptions& o) {
  if (!(o.babbling_s > 0.5) || !std::isfinite(o.babbling_s))
    throw ConfigError("calibration: babbling_s must be > 0.5 s");
  if (o.train_grasps_per_object == 0 || o.heldout_grasps_per_object == 0 ||
      o.test_grasps_per_object == 0)
    throw ConfigError(
        "calibration: at least one training, one validation and one test grasp per object");
  if (o.babbling_stride == 0 || o.forward_model_stride == 0)
    throw ConfigError("calibration: babbling_stride and forward_model_stride must be >= 1");
  if (o.refine_rounds == 0) throw ConfigError("calibration: refine_rounds must be >= 1");
  if (o.polynomial_degree < 1 || o.polynomial_degree > kMaxPolynomialDegree)
    throw ConfigError("calibration: polynomial_degree " + std::to_string(o.polynomial_degree) +
                      " is out of range; the per-joint polynomial takes degree 1.." +
                      std::to_string(kMaxPolynomialDegree));
  for (const std::string& name : o.unseen_objects) {
    const std::optional<SimObject> object = object_from_name(name);
    if (!object || *object == SimObject::FreeSpace) {
      std::string known;
      for (const SimObject c : kCalibrationObjects) known += " " + std::string(object_name(c));
      throw ConfigError("calibration: unseen object '" + name +
                        "' is no object the sim knows; calibration objects:" + known);
    }
  }
  std::size_t trained = 0;
  for (const SimObject c : kCalibrationObjects) trained += is_unseen(o, c) ? 0 : 1;
  if (trained == 0)
    throw ConfigError("calibration: at least one object must be left for paired training");
  seed_splits(o, evaluated_objects(o).size());  // throws when a split outgrows its seeds
}

StageControl control_of(const CalibrationProgressFn& progress, const CancelToken& cancel) {
  StageControl c;
  c.progress = progress;
  c.cancel = cancel;
  return c;
}

void append_rows(Matrix& to, const Matrix& from) {
  if (from.rows == 0) return;
  if (to.cols == 0) to.cols = from.cols;
  to.data.insert(to.data.end(), from.data.begin(), from.data.end());
  to.rows += from.rows;
}

// A model of the run in progress: its artifact folder and the uid its replays carry.
struct RunModel {
  std::string name;  // "p_minus", "p_plus_r1", ...
  std::string uid;   // "<run>.<name>"
  std::filesystem::path folder;
};

// Seeds [range.first, range.first + per_object * objects) as requests, object by object.
void request_split(const SeedRange& range, std::size_t per_object, const char* role,
                   const std::vector<SimObject>& objects, std::vector<SimDemoRequest>& requests,
                   std::vector<std::uint64_t>& seeds) {
  std::uint64_t seed = range.first;
  for (const SimObject object : objects)
    for (std::size_t g = 0; g < per_object; ++g) {
      seeds.push_back(seed);
      requests.push_back({std::string(object_name(object)), seed++, role});
    }
}

// A mapping the held-out demos are replayed through, and the name the report gives it.
struct HeldOutCandidate {
  std::string report_name;
  std::string uid;
  ReplayMappingSource source;
};

}  // namespace

struct CatalogCalibration::State {
  DataRoot root;
  Catalog& catalog;
  std::string rig;
  CalibrationOptions options;
  CalibrationReport report;
  std::string run_id;
  std::string babbling_uid;
  std::optional<MlpRegressor> f_current;
  std::optional<PolynomialBaseline> polynomial;
  std::optional<RunModel> f0, current;
  std::vector<std::string> train_uids, heldout_uids, test_uids;
  ExoUnitSeeds exo;
  std::vector<std::string> replays;  // every committed round's replays, oldest first
  std::size_t rounds = 0;

  State(DataRoot r, Catalog& c) : root(std::move(r)), catalog(c) {}

  std::filesystem::path work() const { return root.path() / "calibration" / run_id; }
  StageControl control(const CalibrationProgressFn& p, const CancelToken& c) const {
    return control_of(p, c);
  }

  void require(bool ok, const char* stage, const char* first) const {
    if (!ok) throw ConfigError(std::string("calibration: ") + stage + " needs " + first + " first");
  }

  // Writes a model of the run as an artifact folder (with the family's polynomial) under a name
  // no earlier stage of the run used, so every replay's mapping_path keeps its model.
  RunModel save_model(const std::string& base, const MlpRegressor& model) const {
    RunModel m;
    m.name = base;
    for (int n = 2; std::filesystem::exists(work() / m.name); ++n)
      m.name = base + "-" + std::to_string(n);
    m.uid = run_id + "." + m.name;
    m.folder = work() / m.name;
    root.ensure_writable();
    learn::save_artifact(
        model, mapping_metadata(options.history_length, {babbling_uid}, options.history_memory),
        m.folder);
    polynomial->save(m.folder / kPolynomialFileName);
    return m;
  }

  // The demos of one split (validation unless said) replayed through each candidate and
  // scored; nullopt when cancelled.
  std::optional<std::vector<MappingEvaluation>> evaluate_held_out(
      const std::vector<HeldOutCandidate>& candidates, const StageControl& control,
      DataSplit split = DataSplit::Validation) {
    std::vector<ReplayMapping> loaded;
    for (const HeldOutCandidate& c : candidates)
      loaded.push_back(ReplayMapping::load(c.source, options.history_length, c.uid));
    std::vector<MappingToScore> mappings;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      mappings.push_back({candidates[i].report_name, candidates[i].uid, &loaded[i]});
    EvaluateStageOptions eo;
    eo.rig = rig;
    eo.robot_exo_seed = exo.robot;
    const EvaluateStageResult r = score_mappings(
        root, catalog, split == DataSplit::Test ? test_uids : heldout_uids, mappings, eo, control);
    if (!r.error.empty()) throw Error("calibration: evaluating " + r.error);
    if (r.cancelled || control.cancelled()) return std::nullopt;
    if (r.scores.size() != candidates.size())
      throw Error("calibration: a mapping drove no complete held-out replay");
    std::vector<MappingEvaluation> out;
    for (const MappingScore& s : r.scores) out.push_back({s.name, s.metrics, s.per_object});
    report.contact_source = r.contact_source;
    report.hold_rule = r.hold_rule;
    return out;
  }

  // Round phase 1: the training demos replayed through the current mapping; the complete
  // replays' uids, or nullopt when cancelled.
  std::optional<std::vector<std::string>> replay_training_demos(std::size_t round,
                                                                const StageControl& control) {
    ReplayMapping mapping = ReplayMapping::load({ReplayMappingKind::Learned, current->folder},
                                                options.history_length, current->uid);
    PairedReplayOptions ro;
    ro.rig = rig;
    ro.history_length_k = options.history_length;
    ro.cancel = control.cancel;
    ro.progress_every_ticks = 1000;
    ro.robot_exo_seed = exo.robot;
    ro.progress = [&](const PairedReplayProgress& p) {
      if (p.replay_uid.empty()) return;  // one event per replayed demo, named by its object
      const auto human = catalog.get_episode(train_uids[p.episodes_done - 1]);
      control.report(stage_event(CalibrationStage::PairedReplay, p.episodes_done, p.episodes_total,
                                 "episodes", human ? human->object : "", {}, round));
    };
    const PairedReplayBatch batch = replay_human_episodes(root, catalog, train_uids, mapping, ro);
    if (!batch.error.empty()) throw Error("calibration: paired replay: " + batch.error);
    if (batch.cancelled || control.cancelled()) return std::nullopt;
    return batch.complete_replay_uids();
  }

  // Round phase 2: g_φ's rows (babbling, every earlier round's replays, this round's) and D_map.
  PairedReplayRows round_rows(const std::vector<std::string>& latest) const {
    const std::size_t k = options.history_length;
    const HistoryMemory memory = options.history_memory;
    PairedReplayRows rows =
        read_paired_replays(root, catalog, latest, k, options.forward_model_stride, memory);
    Matrix gx, gy;
    append_babbling_forward_rows(root, catalog, {babbling_uid}, k, options.babbling_stride, gx, gy,
                                 memory);
    if (!replays.empty()) {
      const PairedReplayRows earlier =
          read_paired_replays(root, catalog, replays, k, options.forward_model_stride, memory);
      append_rows(gx, earlier.gx);
      append_rows(gy, earlier.gy);
    }
    append_rows(gx, rows.gx);
    append_rows(gy, rows.gy);
    rows.gx = std::move(gx);
    rows.gy = std::move(gy);
    return rows;
  }

  FinetuneTraining training(std::size_t round) const {
    FinetuneTraining t;
    t.beta = options.finetune_beta;
    t.lambda = options.finetune_lambda;
    t.learning_rate = options.finetune_learning_rate;
    t.epochs = options.finetune_epochs;
    t.g_epochs = options.g_epochs;
    t.g_hidden = options.g_hidden;
    t.g_layout = options.g_layout;
    t.g_context = options.g_context;
    t.seed = options.seed;
    t.g_seed = options.seed + round;
    t.round = round;
    return t;
  }

  // Everything fitted from an earlier babbling run or earlier demonstrations is stale.
  void forget_rounds() {
    replays.clear();
    report.replay_uids.clear();
    rounds = 0;
    report.rounds.clear();
    report.mappings.clear();
    report.test_mappings.clear();
  }
};

CatalogCalibration::CatalogCalibration(DataRoot root, Catalog& catalog, std::string rig,
                                       CalibrationOptions options)
    : s_(std::make_unique<State>(std::move(root), catalog)) {
  if (rig != "sim")
    throw ConfigError("unknown rig '" + rig +
                      "': calibration runs on the simulated rig ('sim') only");
  validate(options);
  s_->rig = std::move(rig);
  s_->options = std::move(options);
  s_->exo = exo_unit_seeds(s_->options);
  s_->options.human_exo_seed = s_->exo.human;
  s_->options.robot_exo_seed = s_->exo.robot;
  s_->report.options = s_->options;
  s_->report.exo_units = s_->exo;
  s_->report.splits = seed_splits(s_->options, evaluated_objects(s_->options).size());
  const TimeNs now = realtime_now_ns();
  // The run's id, shaped like a mapping uid ("cal-<utc>-<random>").
  s_->run_id =
      "cal-" + make_mapping_uid(now, static_cast<std::uint32_t>(std::random_device{}())).substr(4);
}

CatalogCalibration::~CatalogCalibration() = default;

std::size_t CatalogCalibration::rounds_done() const {
  return s_->rounds;
}
const CalibrationOptions& CatalogCalibration::options() const {
  return s_->options;
}
const CalibrationReport& CatalogCalibration::report() const {
  return s_->report;
}
const std::string& CatalogCalibration::run_id() const {
  return s_->run_id;
}
std::filesystem::path CatalogCalibration::work_folder() const {
  return s_->work();
}

StageResult CatalogCalibration::babble(const CalibrationProgressFn& progress,
                                       const CancelToken& cancel) {
  State& s = *s_;
  BabbleStageOptions b;
  b.rig = s.rig;
  b.duration_s = s.options.babbling_s;
  b.seed = s.options.seed;
  b.live_samples = true;
  b.robot_exo_seed = s.exo.robot;
  const BabbleStageResult r = babble_to_catalog(s.root, s.catalog, b, s.control(progress, cancel));
  if (r.cancelled) return StageResult::Cancelled;
  s.babbling_uid = r.episode_uid;
  s.report.babbling_uids = {r.episode_uid};
  s.report.babbling_samples = r.samples;
  s.f0.reset();
  s.current.reset();
  s.f_current.reset();
  s.polynomial.reset();
  s.report.f0_model.reset();
  s.report.f_plus_model.reset();
  s.report.polynomial_model.reset();
  s.forget_rounds();
  return StageResult::Done;
}

StageResult CatalogCalibration::fit_initial(const CalibrationProgressFn& progress,
                                            const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  s.require(!s.babbling_uid.empty(), "fitting f_θ0", "a babbling run");
  FitStageOptions f;
  f.rig = s.rig;
  f.babbling_uids = {s.babbling_uid};
  f.history_length_k = o.history_length;
  f.history_memory = o.history_memory;
  f.epochs = o.f_epochs;
  f.hidden = o.f_hidden;
  f.layout = o.f_layout;
  f.context = o.f_context;
  f.stride = o.babbling_stride;
  f.polynomial_degree = o.polynomial_degree;
  f.seed = o.seed;
  FitStageResult r = fit_initial_models(s.root, s.catalog, f, s.control(progress, cancel));
  if (r.cancelled) return StageResult::Cancelled;
  s.polynomial = std::move(r.polynomial);
  s.f0 = s.save_model("p_minus", *r.model);
  s.current = s.f0;
  s.report.f0_val_loss = r.val_loss;
  s.report.f0_loss = r.val_loss_history;
  s.report.f0_model = r.model;
  s.report.f_plus_model.reset();
  s.report.polynomial_model = s.polynomial;
  s.f_current = std::move(r.model);
  s.forget_rounds();
  return StageResult::Done;
}

StageResult CatalogCalibration::demonstrate(const CalibrationProgressFn& progress,
                                            const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  // Unseen objects are left out of M.2 and only evaluated (their training seeds stay unused,
  // so the others' seeds do not move; an object in no calibration set comes last, so neither
  // do theirs); validation and test grasps come from their own ranges.
  const std::vector<SimObject> all = evaluated_objects(o);
  const SeedSplits splits = seed_splits(o, all.size());
  std::vector<std::string> objects;
  for (const SimObject object : all) objects.emplace_back(object_name(object));
  std::vector<SimDemoRequest> requests;
  std::vector<std::uint64_t> train_seeds, heldout_seeds, test_seeds;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!is_unseen(o, all[i]))
      request_split({splits.train.first + i * o.train_grasps_per_object, o.train_grasps_per_object},
                    o.train_grasps_per_object, "training", {all[i]}, requests, train_seeds);
  request_split(splits.validation, o.heldout_grasps_per_object, "validation", all, requests,
                heldout_seeds);
  request_split(splits.test, o.test_grasps_per_object, "test", all, requests, test_seeds);
  const SimDemoBatch batch = record_sim_demos(s.root, s.catalog, requests, s.rig,
                                              s.control(progress, cancel), s.exo.human);
  if (batch.cancelled) return StageResult::Cancelled;
  const auto split = batch.episode_uids.begin() + static_cast<std::ptrdiff_t>(train_seeds.size());
  const auto test_split = split + static_cast<std::ptrdiff_t>(heldout_seeds.size());
  s.train_uids.assign(batch.episode_uids.begin(), split);
  s.heldout_uids.assign(split, test_split);
  s.test_uids.assign(test_split, batch.episode_uids.end());
  s.report.test_episode_uids = s.test_uids;
  s.report.test_seeds = std::move(test_seeds);
  s.report.train_episode_uids = s.train_uids;
  s.report.heldout_episode_uids = s.heldout_uids;
  s.report.train_seeds = std::move(train_seeds);
  s.report.heldout_seeds = std::move(heldout_seeds);
  s.report.objects = std::move(objects);
  // Replays of other demonstrations do not pair with these: the rounds start again from f_θ0.
  if (s.f0) {
    s.current = s.f0;
    s.f_current = s.report.f0_model;
  }
  s.forget_rounds();
  return StageResult::Done;
}

StageResult CatalogCalibration::refine_round(const CalibrationProgressFn& progress,
                                             const CancelToken& cancel) {
  State& s = *s_;
  s.require(s.f_current.has_value(), "a replay-and-refine round", "fit_initial (f_θ0)");
  s.require(!s.train_uids.empty(), "a replay-and-refine round", "the human demonstrations");
  const StageControl control = s.control(progress, cancel);
  const std::size_t round = s.rounds + 1;

  // Score the mapping this round starts from, so the report shows what each round bought.
  std::optional<MappingEvaluation> before;
  if (round > 1) {
    const auto ev = s.evaluate_held_out({{"p_plus_round" + std::to_string(round - 1),
                                          s.current->uid,
                                          {ReplayMappingKind::Learned, s.current->folder}}},
                                        control);
    if (!ev) return StageResult::Cancelled;
    before = ev->front();
  }
  const std::optional<std::vector<std::string>> latest = s.replay_training_demos(round, control);
  if (!latest) return StageResult::Cancelled;
  const PairedReplayRows rows = s.round_rows(*latest);
  std::optional<FinetunedModels> models =
      finetune_models(*s.f_current, rows.ft, rows.gx, rows.gy, s.training(round), control);
  if (!models) return StageResult::Cancelled;

  // Commit the round only now, so a cancelled round leaves the state as it was (its complete
  // replays stay in the catalog, linked to their demos, but no later round pairs them).
  const RunModel next = s.save_model("p_plus_r" + std::to_string(round), models->f_plus);
  if (round == 1) s.report.paired_rows = rows.ft.episode.size();
  s.report.g_val_loss = models->g_val_loss;
  if (!s.report.rounds.empty() && before) s.report.rounds.back().p_plus = std::move(before);
  RoundReport rr;
  rr.round = round;
  rr.g_val_loss = models->g_val_loss;
  rr.g_loss = models->g_loss;
  rr.finetune_loss = models->finetune_loss;
  s.report.rounds.push_back(std::move(rr));
  s.replays.insert(s.replays.end(), latest->begin(), latest->end());
  s.report.replay_uids = s.replays;
  s.current = next;
  s.f_current = std::move(models->f_plus);
  s.report.f_plus_model = s.f_current;
  s.rounds = round;
  return StageResult::Done;
}

StageResult CatalogCalibration::evaluate(const CalibrationProgressFn& progress,
                                         const CancelToken& cancel) {
  State& s = *s_;
  s.require(s.rounds > 0, "the evaluation", "at least one replay-and-refine round");
  // The paired baselines see the training replays only (every round's: all are train split).
  const PairedBaselines b = fit_paired_baselines(
      s.root, s.catalog, s.replays, *s.report.f0_model, s.options.history_length,
      s.options.polynomial_degree, s.options.history_memory);
  const std::filesystem::path paired_polynomial = s.work() / "polynomial_paired.json";
  b.polynomial->save(paired_polynomial);
  ReplayMappingSource offset{ReplayMappingKind::Learned, s.f0->folder};
  offset.command_offset_rad = b.free_space_offset_rad;
  ReplayMappingSource oracle{ReplayMappingKind::RobotUnitInverse, {}};
  oracle.robot_exo_seed = s.exo.robot;
  const std::vector<HeldOutCandidate> candidates{
      {"p_minus", s.f0->uid, {ReplayMappingKind::Learned, s.f0->folder}},
      {"p_plus", s.current->uid, {ReplayMappingKind::Learned, s.current->folder}},
      {"polynomial",
       s.f0->uid + ".polynomial",
       {ReplayMappingKind::Polynomial, s.f0->folder / kPolynomialFileName}},
      {"robot_unit_inverse", s.run_id + ".robot_unit_inverse", oracle},
      {"p_minus_offset", s.run_id + ".p_minus_offset", offset},
      {"polynomial_paired",
       s.run_id + ".polynomial_paired",
       {ReplayMappingKind::Polynomial, paired_polynomial}}};
  const StageControl control = s.control(progress, cancel);
  const auto ev = s.evaluate_held_out(candidates, control, DataSplit::Validation);
  if (!ev) return StageResult::Cancelled;
  // The test split once, after every setting and round was fixed: the report's final figures.
  const auto test = s.evaluate_held_out(candidates, control, DataSplit::Test);
  if (!test) return StageResult::Cancelled;
  s.report.rounds.back().p_plus = (*ev)[1];
  s.report.mappings = *ev;
  s.report.test_mappings = *test;
  s.report.free_space_offset_rad = b.free_space_offset_rad;
  return StageResult::Done;
}

StageResult CatalogCalibration::run(CalibrationStep step, const CalibrationProgressFn& progress,
                                    const CancelToken& cancel) {
  switch (step) {
    case CalibrationStep::Babble:
      return babble(progress, cancel);
    case CalibrationStep::FitInitial:
      return fit_initial(progress, cancel);
    case CalibrationStep::Demonstrate:
      return demonstrate(progress, cancel);
    case CalibrationStep::RefineRound:
      return refine_round(progress, cancel);
    case CalibrationStep::Evaluate:
      return evaluate(progress, cancel);
  }
  throw ConfigError("calibration: unknown step");
}

std::vector<CalibrationStep> all_calibration_steps(const CalibrationOptions& options) {
  std::vector<CalibrationStep> steps{CalibrationStep::Babble, CalibrationStep::FitInitial,
                                     CalibrationStep::Demonstrate};
  steps.insert(steps.end(), options.refine_rounds, CalibrationStep::RefineRound);
  steps.push_back(CalibrationStep::Evaluate);
  return steps;
}

StageResult run_calibration_steps(CatalogCalibration& calibration,
                                  const std::vector<CalibrationStep>& steps,
                                  const CalibrationProgressFn& progress,
                                  const CancelToken& cancel) {
  for (const CalibrationStep step : steps)
    if (cancel.cancelled() || calibration.run(step, progress, cancel) == StageResult::Cancelled)
      return StageResult::Cancelled;
  return StageResult::Done;
}

CalibrationReport run_calibration_over_catalog(const DataRoot& root, Catalog& catalog,
                                               const std::string& rig,
                                               const CalibrationOptions& options,
                                               const CalibrationProgressFn& progress,
                                               const CancelToken& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  CatalogCalibration calibration(root, catalog, rig, options);
  const bool done = run_calibration_steps(calibration, all_calibration_steps(options), progress,
                                          cancel) == StageResult::Done;
  CalibrationReport report = calibration.report();
  report.cancelled = !done;
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace seedumi
