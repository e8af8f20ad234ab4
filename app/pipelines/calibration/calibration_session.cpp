// The calibration pipeline stage by stage (paper §4, M.1 + M.2) on the offline sim rig.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "app/pipelines/calibration/calibration_data.hpp"
#include "app/pipelines/calibration/calibration_pipeline.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_finetune.hpp"
#include "drivers/sim/babbling_runner.hpp"

namespace seedumi {
using namespace calibration_detail;

namespace {

bool cancelled(const CancelToken& cancel) {
  return cancel.cancelled();
}

bool is_unseen(const CalibrationOptions& o, SimObject object) {
  return std::find(o.unseen_objects.begin(), o.unseen_objects.end(), object_name(object)) !=
         o.unseen_objects.end();
}

void validate(const CalibrationOptions& o) {
  if (!(o.babbling_s > 0.5) || !std::isfinite(o.babbling_s))
    throw ConfigError("calibration: babbling_s must be > 0.5 s");
  if (o.train_grasps_per_object == 0 || o.heldout_grasps_per_object == 0)
    throw ConfigError("calibration: at least one training and one held-out grasp per object");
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
                        "' is not a calibration object; choose from" + known);
    }
  }
  if (o.unseen_objects.size() >= kCalibrationObjects.size())
    throw ConfigError("calibration: at least one object must be left for paired training");
  if (o.heldout_seed_offset < o.train_grasps_per_object * kCalibrationObjects.size())
    throw ConfigError("calibration: heldout_seed_offset overlaps the training seeds");
}

void emit(const CalibrationProgressFn& progress, CalibrationProgress p) {
  if (progress) progress(p);
}

CalibrationProgress event(CalibrationStage stage, std::size_t round, std::size_t done,
                          std::size_t total, std::string detail = {}) {
  CalibrationProgress p;
  p.stage = stage;
  p.round = round;
  p.done = done;
  p.total = total;
  p.detail = std::move(detail);
  return p;
}

// A fit's per-epoch losses as progress events (f_θ0 and g_φ report alike).
learn::ProgressCallback fit_progress(const CalibrationProgressFn& progress, CalibrationStage stage,
                                     std::size_t round, std::size_t epochs, const char* detail) {
  return [&progress, stage, round, epochs, detail](const learn::TrainProgress& tp) {
    CalibrationProgress p = event(stage, round, tp.epoch, epochs, detail);
    p.train_loss = tp.train_loss;
    p.val_loss = tp.val_loss;
    emit(progress, p);
  };
}

}  // namespace

struct CalibrationSession::State {
  CalibrationOptions options;
  CalibrationReport report;
  SimRobot robot;
  SimHuman human;
  // Babbling: commands and robot encoders, and the rows f_θ0 and g_φ learn from.
  std::vector<JointVector> babble_command_rad;
  std::vector<JointVector> babble_encoder_rad;
  Matrix f_x, f_y, g_x_babble, g_y_babble;
  std::optional<MlpRegressor> f0, f_current;
  std::optional<PolynomialBaseline> polynomial;
  std::vector<Demo> demos, heldout;
  std::vector<Replay> paired;  // every round's replays, oldest first
  std::size_t rounds = 0;

  void require(bool ok, const char* stage, const char* first) const {
    if (!ok) throw ConfigError(std::string("calibration: ") + stage + " needs " + first + " first");
  }

  // Replays every held-out grasp through one mapping and scores the robot against the human.
  std::optional<MappingEvaluation> evaluate_mapping(
      const std::string& name,
      const std::function<std::vector<JointVector>(const Demo&, const Matrix&)>& commands_of,
      const CalibrationProgressFn& progress, const CancelToken& cancel) {
    std::vector<Replay> replays;
    for (std::size_t i = 0; i < heldout.size(); ++i) {
      if (cancelled(cancel)) return std::nullopt;
      const Demo& d = heldout[i];
      Replay r;
      r.object = d.object;
      r.human_rad = d.human_rad;
      const Matrix feat = features_of(d.human_rad, options.history_length);
      replay_commands(robot, r, commands_of(d, feat), d.human_contact);
      replays.push_back(std::move(r));
      emit(progress, event(CalibrationStage::Evaluate, 0, i + 1, heldout.size(),
                           name + " " + std::string(object_name(d.object))));
    }
    return score(name, replays);
  }
};

CalibrationSession::CalibrationSession(CalibrationOptions options) : s_(std::make_unique<State>()) {
  validate(options);
  s_->options = std::move(options);
  s_->report.options = s_->options;
}

CalibrationSession::~CalibrationSession() = default;

std::size_t CalibrationSession::rounds_done() const {
  return s_->rounds;
}
const CalibrationOptions& CalibrationSession::options() const {
  return s_->options;
}
const CalibrationReport& CalibrationSession::report() const {
  return s_->report;
}

StageResult CalibrationSession::babble(const CalibrationProgressFn& progress,
                                       const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  BabblingRunOptions bopt;
  bopt.overrides.duration_s = o.babbling_s;
  bopt.overrides.seed = o.seed;
  bopt.cancel = cancel.flag();
  std::size_t planned = 0;
  bopt.progress = [&](std::size_t done, std::size_t total) {
    planned = total;
    emit(progress, event(CalibrationStage::Babbling, 0, done, total));
  };
  // Every simulated second, the tick itself: the wizard draws command vs encoder live.
  bopt.latest_sample = [&](const BabblingSample& sample) {
    CalibrationProgress p =
        event(CalibrationStage::Babbling, 0,
              static_cast<std::size_t>(std::llround(sample.t_s * 1000.0)), planned);
    p.sample = CalibrationSample{sample.command_rad, sample.encoder_rad};
    emit(progress, p);
  };
  const BabblingRun run =
      run_babbling(s.robot, load_babbling_protocol(default_babbling_protocol_path()), bopt);
  if (run.cancelled || cancelled(cancel)) return StageResult::Cancelled;
  s.babble_command_rad.clear();
  s.babble_encoder_rad.clear();
  for (const auto& sample : run.samples) {
    s.babble_encoder_rad.push_back(sample.encoder_rad);
    s.babble_command_rad.push_back(sample.command_rad);
  }
  s.report.babbling_samples = run.samples.size();
  const Matrix feat = features_of(s.babble_encoder_rad, o.history_length);
  s.f_x = Matrix();
  s.f_y = Matrix();
  s.g_x_babble = Matrix();
  s.g_y_babble = Matrix();
  std::vector<float> g_in;
  for (std::size_t i = 0; i < feat.rows; i += o.babbling_stride) {
    append_row(s.f_x, feat.row(i), feat.cols);
    append_joints(s.f_y, s.babble_command_rad[i]);
    g_in.clear();
    for (std::size_t j = 0; j < kJointCount; ++j)
      g_in.push_back(static_cast<float>(s.babble_command_rad[i][j]));
    g_in.insert(g_in.end(), feat.row(i) + kJointCount, feat.row(i) + feat.cols);
    append_row(s.g_x_babble, g_in.data(), g_in.size());
    append_joints(s.g_y_babble, s.babble_encoder_rad[i]);
  }
  // Anything fitted on an earlier babbling run is stale now.
  s.f0.reset();
  s.f_current.reset();
  s.polynomial.reset();
  s.paired.clear();
  s.rounds = 0;
  s.report.rounds.clear();
  s.report.mappings.clear();
  return StageResult::Done;
}

StageResult CalibrationSession::fit_initial(const CalibrationProgressFn& progress,
                                            const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  s.require(!s.babble_encoder_rad.empty(), "fitting f_θ0", "a babbling run");
  learn::TrainReport f_report;
  MlpRegressor f0 =
      MlpRegressor::train(s.f_x, s.f_y,
                          mlp_config(o.f_layout, o.f_context, learn::ContextTraining::Frozen,
                                     o.f_hidden, o.f_epochs, o.seed),
                          fit_progress(progress, CalibrationStage::FitMapping, 0, o.f_epochs, "f0"),
                          cancel.flag(), &f_report);
  if (f_report.stop == learn::TrainStop::Cancelled || cancelled(cancel))
    return StageResult::Cancelled;
  s.report.f0_val_loss = f_report.best_val_loss;
  s.report.f0_loss.clear();
  for (const auto& h : f_report.history) s.report.f0_loss.push_back(h.val_loss);
  PolynomialFitOptions popt;
  popt.degree = o.polynomial_degree;
  s.polynomial = PolynomialBaseline::fit(s.babble_encoder_rad, s.babble_command_rad, popt);
  s.f0 = f0;
  s.f_current = std::move(f0);
  s.paired.clear();
  s.rounds = 0;
  s.report.rounds.clear();
  s.report.f0_model = s.f0;
  s.report.f_plus_model.reset();
  s.report.polynomial_model = s.polynomial;
  return StageResult::Done;
}

StageResult CalibrationSession::demonstrate(const CalibrationProgressFn& progress,
                                            const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  std::vector<Demo> demos;
  std::vector<Demo> heldout;
  std::vector<std::uint64_t> train_seeds;
  std::vector<std::uint64_t> heldout_seeds;
  std::vector<std::string> objects;
  std::size_t training_objects = 0;
  for (const SimObject object : kCalibrationObjects)
    if (!is_unseen(o, object)) ++training_objects;
  const std::size_t total = training_objects * o.train_grasps_per_object +
                            kCalibrationObjects.size() * o.heldout_grasps_per_object;
  auto step = [&](const Demo& d) {
    emit(progress, event(CalibrationStage::Demonstrations, 0, demos.size() + heldout.size(), total,
                         std::string(object_name(d.object))));
  };
  // Unseen objects are left out of M.2 and only evaluated.
  std::uint64_t next_seed = o.seed;
  for (const SimObject object : kCalibrationObjects) {
    objects.emplace_back(object_name(object));
    if (is_unseen(o, object)) continue;
    for (std::size_t g = 0; g < o.train_grasps_per_object; ++g) {
      if (cancelled(cancel)) return StageResult::Cancelled;
      train_seeds.push_back(next_seed);
      demos.push_back(calibration_detail::demonstrate(s.human, object, next_seed++));
      step(demos.back());
    }
  }
  next_seed = o.seed + o.heldout_seed_offset;
  for (const SimObject object : kCalibrationObjects)
    for (std::size_t g = 0; g < o.heldout_grasps_per_object; ++g) {
      if (cancelled(cancel)) return StageResult::Cancelled;
      heldout_seeds.push_back(next_seed);
      heldout.push_back(calibration_detail::demonstrate(s.human, object, next_seed++));
      step(heldout.back());
    }
  s.demos = std::move(demos);
  s.heldout = std::move(heldout);
  s.report.train_seeds = std::move(train_seeds);
  s.report.heldout_seeds = std::move(heldout_seeds);
  s.report.objects = std::move(objects);
  s.paired.clear();  // replays of other demonstrations do not pair with these
  if (s.f0) s.f_current = s.f0;
  s.rounds = 0;
  s.report.rounds.clear();
  return StageResult::Done;
}

StageResult CalibrationSession::refine_round(const CalibrationProgressFn& progress,
                                             const CancelToken& cancel) {
  State& s = *s_;
  const CalibrationOptions& o = s.options;
  s.require(s.f_current.has_value(), "a replay-and-refine round", "fit_initial (f_θ0)");
  s.require(!s.demos.empty(), "a replay-and-refine round", "the human demonstrations");
  const std::size_t round = s.rounds + 1;

  // Score the mapping this round starts from, so the report shows what each round bought.
  std::optional<MappingEvaluation> before;
  if (round > 1) {
    before = s.evaluate_mapping(
        "p_plus_round" + std::to_string(round - 1),
        [&](const Demo&, const Matrix& feat) { return predict_mlp(*s.f_current, feat); }, progress,
        cancel);
    if (!before) return StageResult::Cancelled;
  }

  std::vector<Replay> latest;
  for (std::size_t d = 0; d < s.demos.size(); ++d) {
    if (cancelled(cancel)) return StageResult::Cancelled;
    Replay r;
    r.object = s.demos[d].object;
    r.human_rad = s.demos[d].human_rad;
    r.features = features_of(r.human_rad, o.history_length);
    replay_commands(s.robot, r, predict_mlp(*s.f_current, r.features), s.demos[d].human_contact);
    latest.push_back(std::move(r));
    emit(progress, event(CalibrationStage::PairedReplay, round, d + 1, s.demos.size(),
                         std::string(object_name(s.demos[d].object))));
  }
  std::vector<Replay> paired = s.paired;
  paired.insert(paired.end(), std::make_move_iterator(latest.begin()),
                std::make_move_iterator(latest.end()));

  // g_φ on every replay so far plus babbling; Eq. 1's replay term uses this round's commands.
  Matrix gx = s.g_x_babble;
  Matrix gy = s.g_y_babble;
  for (const Replay& r : paired) append_forward_rows(r, gx, gy, o.forward_model_stride);
  const learn::FineTuneData ft = finetune_data(paired, paired.size() - s.demos.size());
  learn::TrainReport g_report;
  const MlpRegressor g = MlpRegressor::train(
      gx, gy,
      mlp_config(o.g_layout, o.g_context, learn::ContextTraining::Learned, o.g_hidden, o.g_epochs,
                 o.seed + round),
      fit_progress(progress, CalibrationStage::FitForwardModel, round, o.g_epochs, "g"),
      cancel.flag(), &g_report);
  if (g_report.stop == learn::TrainStop::Cancelled || cancelled(cancel))
    return StageResult::Cancelled;

  learn::FineTuneConfig fcfg;
  fcfg.epochs = o.finetune_epochs;
  fcfg.beta = o.finetune_beta;
  fcfg.lambda = o.finetune_lambda;
  fcfg.learning_rate = o.finetune_learning_rate;
  fcfg.seed = o.seed;
  learn::FineTuneReport ft_report;
  MlpRegressor f_next = learn::fine_tune_mapping(
      *s.f_current, g, ft, fcfg,
      [&](const learn::FineTuneProgress& fp) {
        CalibrationProgress p =
            event(CalibrationStage::FineTune, round, fp.epoch, o.finetune_epochs, "f");
        p.train_loss = fp.total;
        p.val_loss = fp.forward_term;
        emit(progress, p);
      },
      cancel.flag(), &ft_report);
  if (ft_report.cancelled || cancelled(cancel)) return StageResult::Cancelled;

  // Commit the round only now, so a cancelled round leaves the session as it was.
  if (round == 1) s.report.paired_rows = ft.episode.size();
  s.report.g_val_loss = g_report.best_val_loss;
  if (!s.report.rounds.empty() && before) s.report.rounds.back().p_plus = std::move(before);
  RoundReport rr;
  rr.round = round;
  rr.g_val_loss = g_report.best_val_loss;
  for (const auto& h : g_report.history) rr.g_loss.push_back(h.val_loss);
  for (const auto& h : ft_report.history) rr.finetune_loss.push_back(h.total);
  s.report.rounds.push_back(std::move(rr));
  s.paired = std::move(paired);
  s.f_current = std::move(f_next);
  s.report.f_plus_model = s.f_current;
  s.rounds = round;
  return StageResult::Done;
}

StageResult CalibrationSession::evaluate(const CalibrationProgressFn& progress,
                                         const CancelToken& cancel) {
  State& s = *s_;
  s.require(s.rounds > 0, "the evaluation", "at least one replay-and-refine round");
  std::vector<MappingEvaluation> mappings;
  const std::array<std::pair<std::string, const MlpRegressor*>, 2> learned{
      {{"p_minus", &*s.f0}, {"p_plus", &*s.f_current}}};
  for (const auto& [name, f] : learned) {
    const MlpRegressor* model = f;
    auto ev = s.evaluate_mapping(
        name, [&](const Demo&, const Matrix& feat) { return predict_mlp(*model, feat); }, progress,
        cancel);
    if (!ev) return StageResult::Cancelled;
    mappings.push_back(std::move(*ev));
  }
  auto poly = s.evaluate_mapping(
      "polynomial",
      [&](const Demo& d, const Matrix&) { return predict_poly(*s.polynomial, d.human_rad); },
      progress, cancel);
  if (!poly) return StageResult::Cancelled;
  mappings.push_back(std::move(*poly));
  s.report.rounds.back().p_plus = mappings[1];
  s.report.mappings = std::move(mappings);
  return StageResult::Done;
}

}  // namespace seedumi
