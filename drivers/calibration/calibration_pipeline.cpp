#include "drivers/calibration/calibration_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>

#include "core/errors.hpp"
#include "core/learn/mapping_finetune.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/history.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "drivers/sim/babbling_runner.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {
namespace {

using learn::Matrix;
using learn::MlpRegressor;

struct Cancelled {};

void check_cancel(const std::atomic<bool>* cancel) {
  if (cancel != nullptr && cancel->load()) throw Cancelled{};
}

// e_t ⊕ h_t rows of one encoder trace, 1 kHz.
Matrix features_of(const std::vector<JointVector>& encoders_rad, std::size_t k) {
  std::vector<TimedEncoderReading> trace(encoders_rad.size());
  for (std::size_t i = 0; i < trace.size(); ++i) {
    trace[i].t_s = static_cast<double>(i) * 1e-3;
    trace[i].encoder_rad = encoders_rad[i];
  }
  HistoryConfig config;
  config.history_length = k;
  const HistoryMatrix h = build_history(trace, config);
  Matrix m(h.rows, h.cols);
  for (std::size_t i = 0; i < h.values.size(); ++i) m.data[i] = static_cast<float>(h.values[i]);
  return m;
}

void append_row(Matrix& m, const float* values, std::size_t count) {
  if (m.cols == 0) m.cols = count;
  m.data.insert(m.data.end(), values, values + count);
  ++m.rows;
}

void append_joints(Matrix& m, const JointVector& v) {
  std::array<float, kJointCount> f{};
  for (std::size_t j = 0; j < kJointCount; ++j) f[j] = static_cast<float>(v[j]);
  append_row(m, f.data(), kJointCount);
}

// One grasp demonstration and what the robot did replaying it.
struct Replay {
  SimObject object = SimObject::FreeSpace;
  std::vector<JointVector> human_rad;
  std::vector<JointVector> robot_rad;
  std::vector<JointVector> command_rad;
  std::vector<std::uint8_t> contact;  // sim ground truth, either hand touching the object
  Matrix features;                    // human-side e_h ⊕ h_h
};

// Open-loop replay: the commands depend only on the human trace, so they are predicted in one
// batch and then streamed to the robot tick by tick.
void replay_commands(SimRobot& robot, Replay& r, const std::vector<JointVector>& commands,
                     const std::vector<std::uint8_t>& human_contact) {
  r.command_rad = commands;
  r.robot_rad.clear();
  r.contact.assign(commands.size(), 0);
  robot.set_object(r.object, commands.front());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const RobotStep& s = robot.step(commands[i]);
    r.robot_rad.push_back(s.encoder_rad);
    r.contact[i] = (human_contact[i] != 0U || s.contact.any()) ? 1U : 0U;
  }
}

std::vector<JointVector> predict_mlp(const MlpRegressor& f, const Matrix& x) {
  const Matrix y = f.predict(x);
  std::vector<JointVector> out(y.rows);
  for (std::size_t r = 0; r < y.rows; ++r)
    for (std::size_t j = 0; j < kJointCount; ++j) out[r][j] = static_cast<double>(y.at(r, j));
  return out;
}

std::vector<JointVector> predict_poly(const PolynomialBaseline& p,
                                      const std::vector<JointVector>& e) {
  std::vector<JointVector> out;
  out.reserve(e.size());
  for (const auto& v : e) out.push_back(p.predict(v));
  return out;
}

struct Demo {
  SimObject object = SimObject::FreeSpace;
  std::vector<JointVector> human_rad;
  std::vector<std::uint8_t> human_contact;
};

Demo demonstrate(SimHuman& human, SimObject object, std::uint64_t seed) {
  const HumanTrace trace = human.run(default_intent(object), object, seed);
  if (trace.samples.empty())
    throw ConfigError(std::string("sim human produced an empty grasp for ") +
                      std::string(object_name(object)));
  Demo d;
  d.object = object;
  for (const auto& s : trace.samples) {
    d.human_rad.push_back(s.encoder_rad);
    d.human_contact.push_back(s.contact.any() ? 1U : 0U);
  }
  return d;
}

// The history part of a feature row (everything after e_t): g's context h.
Matrix context_of(const Matrix& features) {
  Matrix c(features.rows, features.cols - kJointCount);
  for (std::size_t r = 0; r < features.rows; ++r)
    for (std::size_t col = 0; col < c.cols; ++col) c.at(r, col) = features.at(r, col + kJointCount);
  return c;
}

TrackingMetrics metrics_of(const std::vector<const Replay*>& replays) {
  std::vector<JointVector> h;
  std::vector<JointVector> r;
  std::vector<std::uint8_t> c;
  for (const Replay* p : replays) {
    h.insert(h.end(), p->human_rad.begin(), p->human_rad.end());
    r.insert(r.end(), p->robot_rad.begin(), p->robot_rad.end());
    c.insert(c.end(), p->contact.begin(), p->contact.end());
  }
  return tracking_metrics(h, r, c);
}

bool is_unseen(const CalibrationOptions& o, SimObject object) {
  return std::find(o.unseen_objects.begin(), o.unseen_objects.end(), object) !=
         o.unseen_objects.end();
}

// g_φ rows of one paired replay: [q_r | h_h] -> e_r.
void append_forward_rows(const Replay& r, Matrix& gx, Matrix& gy) {
  const Matrix ctx = context_of(r.features);
  std::vector<float> g_in;
  for (std::size_t i = 0; i < r.human_rad.size(); ++i) {
    g_in.clear();
    for (std::size_t j = 0; j < kJointCount; ++j)
      g_in.push_back(static_cast<float>(r.command_rad[i][j]));
    g_in.insert(g_in.end(), ctx.row(i), ctx.row(i) + ctx.cols);
    append_row(gx, g_in.data(), g_in.size());
    append_joints(gy, r.robot_rad[i]);
  }
}

// D_map for Eq. 1 from paired[first..]: (e_h ⊕ h_h, h_h, e_h, q_r) per row.
learn::FineTuneData finetune_data(const std::vector<Replay>& paired, std::size_t first) {
  learn::FineTuneData ft;
  for (std::size_t e = first; e < paired.size(); ++e) {
    const Replay& r = paired[e];
    const Matrix ctx = context_of(r.features);
    for (std::size_t i = 0; i < r.human_rad.size(); ++i) {
      append_row(ft.x_human, r.features.row(i), r.features.cols);
      append_row(ft.g_context, ctx.row(i), ctx.cols);
      append_joints(ft.e_human, r.human_rad[i]);
      append_joints(ft.q_replay, r.command_rad[i]);
      ft.episode.push_back(static_cast<std::uint32_t>(e));
    }
  }
  return ft;
}

using CommandsOf =
    std::function<std::vector<JointVector>(const Demo& demo, const Matrix& features)>;

// Replays every held-out demonstration through one mapping and scores the robot's encoders
// against the human's, overall and per object.
MappingEvaluation evaluate_mapping(const std::string& name, SimRobot& robot,
                                   const std::vector<Demo>& heldout, const CommandsOf& commands_of,
                                   const CalibrationOptions& o,
                                   const std::function<void(const std::string&, const std::string&)>& say) {
  std::vector<Replay> replays;
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    const Demo& d = heldout[i];
    Replay r;
    r.object = d.object;
    r.human_rad = d.human_rad;
    const Matrix feat = features_of(d.human_rad, o.history_length);
    replay_commands(robot, r, commands_of(d, feat), d.human_contact);
    replays.push_back(std::move(r));
    say("evaluate", name + " " + std::string(object_name(d.object)) + " (" + std::to_string(i + 1) +
                        "/" + std::to_string(heldout.size()) + ")");
  }
  MappingEvaluation ev;
  ev.name = name;
  std::vector<const Replay*> all;
  for (const auto& r : replays) all.push_back(&r);
  ev.overall = metrics_of(all);
  for (const SimObject object : kCalibrationObjects) {
    std::vector<const Replay*> mine;
    for (const auto& r : replays)
      if (r.object == object) mine.push_back(&r);
    if (!mine.empty()) ev.per_object.emplace(std::string(object_name(object)), metrics_of(mine));
  }
  return ev;
}

void validate(const CalibrationOptions& o) {
  if (!(o.babbling_s > 0.5) || !std::isfinite(o.babbling_s))
    throw ConfigError("calibration: babbling_s must be > 0.5 s");
  if (o.train_grasps_per_object == 0 || o.heldout_grasps_per_object == 0)
    throw ConfigError("calibration: at least one training and one held-out grasp per object");
  if (o.babbling_stride == 0) throw ConfigError("calibration: babbling_stride must be >= 1");
  if (o.refine_rounds == 0) throw ConfigError("calibration: refine_rounds must be >= 1");
  if (o.unseen_objects.size() >= kCalibrationObjects.size())
    throw ConfigError("calibration: at least one object must be left for paired training");
  if (o.heldout_seed_offset < o.train_grasps_per_object * kCalibrationObjects.size())
    throw ConfigError("calibration: heldout_seed_offset overlaps the training seeds");
}

learn::MlpConfig mlp_config(learn::MlpLayout layout, const std::vector<std::size_t>& hidden,
                            std::size_t epochs, std::uint64_t seed) {
  learn::MlpConfig c;
  c.shape.layout = layout;
  c.shape.groups = layout == learn::MlpLayout::JointLocal ? kJointCount : 1;
  c.hidden_sizes = hidden;
  c.max_epochs = epochs;
  c.patience_epochs = 5;
  c.batch_size = 256;
  c.seed = seed;
  return c;
}

}  // namespace

CalibrationOptions calibration_options(CalibrationScale scale) {
  CalibrationOptions o;
  switch (scale) {
    case CalibrationScale::Tiny:
      o.babbling_s = 200.0;  // the sweeps reach the last finger at ~190 s
      o.train_grasps_per_object = 1;
      o.heldout_grasps_per_object = 1;
      o.f_hidden = {16};
      o.g_hidden = {16};
      o.f_epochs = 3;
      o.g_epochs = 3;
      o.finetune_epochs = 1;
      o.babbling_stride = 40;
      break;
    case CalibrationScale::Quick:
      break;
    case CalibrationScale::Paper:
      o.babbling_s = 600.0;
      o.train_grasps_per_object = 50;  // 5 objects x 50 = 250 paired episodes
      o.heldout_grasps_per_object = 5;
      o.f_hidden = {256, 256};
      o.g_hidden = {256, 256};
      o.f_epochs = 200;
      o.g_epochs = 200;
      o.finetune_epochs = 20;
      o.babbling_stride = 1;
      break;
  }
  return o;
}

CalibrationReport run_calibration(const CalibrationOptions& o, const CalibrationProgress& progress,
                                  const std::atomic<bool>* cancel) {
  validate(o);
  const auto t0 = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& stage, const std::string& what) {
    if (progress) progress(stage, what);
  };
  CalibrationReport report;
  report.options = o;
  try {
    SimRobot robot;
    SimHuman human;

    // M.1: babbling in free space -> f_θ0 and the polynomial baseline.
    say("babbling", std::to_string(o.babbling_s) + " s");
    BabblingRunOptions bopt;
    bopt.overrides.duration_s = o.babbling_s;
    bopt.overrides.seed = o.seed;
    bopt.cancel = cancel;
    const BabblingRun run =
        run_babbling(robot, load_babbling_protocol(default_babbling_protocol_path()), bopt);
    check_cancel(cancel);
    report.babbling_samples = run.samples.size();
    std::vector<JointVector> b_enc;
    std::vector<JointVector> b_cmd;
    for (const auto& s : run.samples) {
      b_enc.push_back(s.encoder_rad);
      b_cmd.push_back(s.command_rad);
    }
    const Matrix b_feat = features_of(b_enc, o.history_length);
    Matrix fx;
    Matrix fy;
    Matrix gx_babble;
    Matrix gy_babble;
    for (std::size_t i = 0; i < b_feat.rows; i += o.babbling_stride) {
      append_row(fx, b_feat.row(i), b_feat.cols);
      append_joints(fy, b_cmd[i]);
      std::vector<float> g_in;
      for (std::size_t j = 0; j < kJointCount; ++j) g_in.push_back(static_cast<float>(b_cmd[i][j]));
      g_in.insert(g_in.end(), b_feat.row(i) + kJointCount, b_feat.row(i) + b_feat.cols);
      append_row(gx_babble, g_in.data(), g_in.size());
      append_joints(gy_babble, b_enc[i]);
    }
    say("fit_f0", std::to_string(fx.rows) + " rows x " + std::to_string(fx.cols) + " features");
    learn::TrainReport f_report;
    const MlpRegressor f0 = MlpRegressor::train(
        fx, fy, mlp_config(o.f_layout, o.f_hidden, o.f_epochs, o.seed),
        [&](const learn::TrainProgress& p) {
          say("fit_f0", "epoch " + std::to_string(p.epoch) + " val " + std::to_string(p.val_loss));
        },
        cancel, &f_report);
    check_cancel(cancel);
    report.f0_val_loss = f_report.best_val_loss;
    PolynomialFitOptions popt;
    popt.degree = o.polynomial_degree;
    const PolynomialBaseline poly = PolynomialBaseline::fit(b_enc, b_cmd, popt);

    // Human demonstrations (the unseen objects are left out of M.2 and only evaluated).
    std::vector<Demo> demos;
    std::uint64_t next_seed = o.seed;
    for (const SimObject object : kCalibrationObjects) {
      report.objects.emplace_back(object_name(object));
      if (is_unseen(o, object)) continue;
      for (std::size_t g = 0; g < o.train_grasps_per_object; ++g) {
        check_cancel(cancel);
        const std::uint64_t seed = next_seed++;
        report.train_seeds.push_back(seed);
        demos.push_back(demonstrate(human, object, seed));
      }
    }
    std::vector<Demo> heldout;
    next_seed = o.seed + o.heldout_seed_offset;
    for (const SimObject object : kCalibrationObjects)
      for (std::size_t g = 0; g < o.heldout_grasps_per_object; ++g) {
        const std::uint64_t seed = next_seed++;
        report.heldout_seeds.push_back(seed);
        heldout.push_back(demonstrate(human, object, seed));
      }

    // M.2, round by round: paired replay of the same demonstrations through the current mapping,
    // g_φ refitted on every replay so far (+ babbling), then Eq. 1 from the current mapping.
    MlpRegressor f_current = f0;
    std::vector<Replay> paired;
    learn::FineTuneConfig fcfg;
    fcfg.epochs = o.finetune_epochs;
    fcfg.beta = o.finetune_beta;
    fcfg.lambda = o.finetune_lambda;
    fcfg.learning_rate = o.finetune_learning_rate;
    fcfg.seed = o.seed;
    for (std::size_t round = 1; round <= o.refine_rounds; ++round) {
      const std::string tag = "round " + std::to_string(round) + ": ";
      std::vector<Replay> latest;
      for (std::size_t d = 0; d < demos.size(); ++d) {
        check_cancel(cancel);
        Replay r;
        r.object = demos[d].object;
        r.human_rad = demos[d].human_rad;
        r.features = features_of(r.human_rad, o.history_length);
        replay_commands(robot, r, predict_mlp(f_current, r.features), demos[d].human_contact);
        say("paired_replay", tag + std::string(object_name(r.object)) + " seed " +
                                 std::to_string(report.train_seeds[d]) + " (" +
                                 std::to_string(d + 1) + "/" + std::to_string(demos.size()) + ")");
        latest.push_back(std::move(r));
      }
      Matrix gx = gx_babble;
      Matrix gy = gy_babble;
      paired.insert(paired.end(), std::make_move_iterator(latest.begin()),
                    std::make_move_iterator(latest.end()));
      for (const Replay& r : paired) append_forward_rows(r, gx, gy);
      // Eq. 1's replay term pulls toward the latest round's commands only.
      const learn::FineTuneData ft = finetune_data(paired, paired.size() - demos.size());
      if (round == 1) report.paired_rows = ft.episode.size();
      say("fit_g", tag + std::to_string(gx.rows) + " rows");
      learn::TrainReport g_report;
      const MlpRegressor g = MlpRegressor::train(
          gx, gy, mlp_config(o.g_layout, o.g_hidden, o.g_epochs, o.seed + round),
          [&](const learn::TrainProgress& p) {
            say("fit_g", tag + "epoch " + std::to_string(p.epoch) + " val " +
                             std::to_string(p.val_loss));
          },
          cancel, &g_report);
      check_cancel(cancel);
      report.g_val_loss = g_report.best_val_loss;
      learn::FineTuneReport ft_report;
      f_current = learn::fine_tune_mapping(
          f_current, g, ft, fcfg,
          [&](const learn::FineTuneProgress& p) {
            say("finetune", tag + "epoch " + std::to_string(p.epoch) + " total " +
                                std::to_string(p.total));
          },
          cancel, &ft_report);
      check_cancel(cancel);
      RoundReport rr;
      rr.round = round;
      rr.g_val_loss = g_report.best_val_loss;
      for (const auto& h : ft_report.history) rr.finetune_loss.push_back(h.total);
      if (round < o.refine_rounds) {  // every round but the last is judged here; the last below
        rr.p_plus = evaluate_mapping("p_plus_round" + std::to_string(round), robot, heldout,
                                     [&](const Demo& d, const Matrix& feat) {
                                       (void)d;
                                       return predict_mlp(f_current, feat);
                                     },
                                     o, say);
      }
      report.rounds.push_back(std::move(rr));
    }

    // Evaluation on held-out grasps: each mapping replayed on the robot.
    report.mappings.push_back(evaluate_mapping(
        "p_minus", robot, heldout,
        [&](const Demo&, const Matrix& feat) { return predict_mlp(f0, feat); }, o, say));
    report.mappings.push_back(evaluate_mapping(
        "p_plus", robot, heldout,
        [&](const Demo&, const Matrix& feat) { return predict_mlp(f_current, feat); }, o, say));
    report.mappings.push_back(evaluate_mapping(
        "polynomial", robot, heldout,
        [&](const Demo& d, const Matrix&) { return predict_poly(poly, d.human_rad); }, o, say));
    if (!report.rounds.empty()) report.rounds.back().p_plus = report.mappings[1];
    report.f0_model = f0;
    report.f_plus_model = f_current;
    report.polynomial_model = poly;
  } catch (const Cancelled&) {
    report.cancelled = true;
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

namespace {
nlohmann::json summary(const TrackingMetrics& m) {
  return {{"free_rmse_rad", m.free_space.overall_rmse_rad},
          {"free_max_abs_rad", m.free_space.overall_max_abs_rad},
          {"free_samples", m.free_space.overall_samples},
          {"contact_rmse_rad", m.contact.overall_rmse_rad},
          {"contact_max_abs_rad", m.contact.overall_max_abs_rad},
          {"contact_samples", m.contact.overall_samples},
          {"all_rmse_rad", m.all.overall_rmse_rad},
          {"all_max_abs_rad", m.all.overall_max_abs_rad}};
}
}  // namespace

nlohmann::json to_json(const CalibrationReport& r) {
  nlohmann::json j{{"cancelled", r.cancelled},
                   {"wall_s", r.wall_s},
                   {"babbling_s", r.options.babbling_s},
                   {"babbling_samples", r.babbling_samples},
                   {"paired_episodes", r.train_seeds.size()},
                   {"paired_rows", r.paired_rows},
                   {"heldout_episodes", r.heldout_seeds.size()},
                   {"train_seeds", r.train_seeds},
                   {"heldout_seeds", r.heldout_seeds},
                   {"objects", r.objects},
                   {"f0_val_loss", r.f0_val_loss},
                   {"g_val_loss", r.g_val_loss}};
  nlohmann::json maps = nlohmann::json::object();
  for (const auto& m : r.mappings) {
    nlohmann::json e = summary(m.overall);
    nlohmann::json per = nlohmann::json::object();
    for (const auto& [name, metrics] : m.per_object) per[name] = summary(metrics);
    e["per_object"] = std::move(per);
    maps[m.name] = std::move(e);
  }
  j["mappings"] = std::move(maps);
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& rr : r.rounds) {
    nlohmann::json e{{"round", rr.round},
                     {"g_val_loss", rr.g_val_loss},
                     {"finetune_loss", rr.finetune_loss}};
    if (rr.p_plus) e["p_plus"] = summary(rr.p_plus->overall);
    rounds.push_back(std::move(e));
  }
  j["rounds"] = std::move(rounds);
  nlohmann::json unseen = nlohmann::json::array();
  for (const SimObject object : r.options.unseen_objects) unseen.push_back(object_name(object));
  j["unseen_objects"] = std::move(unseen);
  return j;
}

}  // namespace seedumi
