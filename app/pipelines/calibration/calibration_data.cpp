// Data plumbing of the calibration pipeline (see calibration_data.hpp).
#include "app/pipelines/calibration/calibration_data.hpp"

#include "core/errors.hpp"
#include "core/mapping/history.hpp"
#include "drivers/sim/grasp_intent.hpp"

namespace seedumi::calibration_detail {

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

Demo demonstrate(SimHuman& human, SimObject object, std::uint64_t seed) {
  const HumanTrace trace = human.run(default_intent(object), object, seed);
  if (trace.samples.empty())
    throw ConfigError(std::string("sim human produced an empty grasp for ") +
                      std::string(object_name(object)));
  Demo d;
  d.object = object;
  d.seed = seed;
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

// g_φ rows of one paired replay: [q_r | h_h] -> e_r.
void append_forward_rows(const Replay& r, Matrix& gx, Matrix& gy, std::size_t stride) {
  const Matrix ctx = context_of(r.features);
  std::vector<float> g_in;
  for (std::size_t i = 0; i < r.human_rad.size(); i += stride) {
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

MappingEvaluation score(const std::string& name, const std::vector<Replay>& replays) {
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

learn::MlpConfig mlp_config(learn::MlpLayout layout, PoseContext context,
                            learn::ContextTraining training, const std::vector<std::size_t>& hidden,
                            std::size_t epochs, std::uint64_t seed) {
  learn::MlpConfig c;
  const bool local = layout == learn::MlpLayout::JointLocal;
  c.shape.layout = layout;
  c.shape.groups = local ? kJointCount : 1;
  c.shape.context_width = local && context == PoseContext::Pose ? kJointCount : 0;
  c.context_training = training;
  c.hidden_sizes = hidden;
  c.max_epochs = epochs;
  c.patience_epochs = 5;
  c.batch_size = 256;
  c.seed = seed;
  return c;
}

}  // namespace seedumi::calibration_detail
