// Benchmark of the encoder-to-command mapping: training time on 10 min of 100 Hz synthetic
// 20-joint data (60 000 samples, K = 8 history), real-time inference per step, and Eq. 1
// fine-tuning at paper scale (250 paired episodes of ~3.5 s at 1 kHz = 875 000 rows).
// Prints JSON. Usage:
//   learn_bench [max_epochs=100] [artifact_dir=/tmp/seedumi_learn_bench]
//               [layout=joint-local|joint-local-pose|dense] [hidden=64,64]
//               [finetune_epochs=0 (skip)]
// joint-local-pose is the calibration default: each joint's net also sees the 20-joint pose,
// frozen at zero for the f fit (as f_θ0 on babbling), learned by g and by Eq. 1.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/learn/mapping_finetune.hpp"
#include "core/learn/mapping_model.hpp"
#include "core/mapping/history.hpp"

using namespace seedumi::learn;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kJoints = 20;
constexpr std::size_t kK = 8;
constexpr double kRateHz = 100.0;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Smooth encoder trajectories (sums of slow sinusoids) and a nonlinear, direction-dependent
// command: the shape of the problem M.1 solves (kinematics + hysteresis), with a known answer.
void make_data(std::size_t samples, Matrix& x, Matrix& y, bool cross_joint) {
  const std::size_t width = seedumi::HistoryFeatures::feature_count(kK);
  std::vector<std::vector<float>> enc(samples + kK, std::vector<float>(kJoints));
  for (std::size_t t = 0; t < enc.size(); ++t)
    for (std::size_t j = 0; j < kJoints; ++j) {
      const double s = static_cast<double>(t) / kRateHz;
      const double jd = static_cast<double>(j);
      enc[t][j] = static_cast<float>(0.6 * std::sin(0.7 * s * (1.0 + 0.05 * jd) + jd) +
                                     0.3 * std::sin(2.3 * s + 0.5 * jd) +
                                     0.1 * std::sin(5.1 * s * (1.0 + 0.02 * jd)));
    }
  x = Matrix(samples, width);
  y = Matrix(samples, kJoints);
  // The features come from core/mapping's HistoryBuilder, the extractor of the live path.
  seedumi::HistoryConfig history;
  history.history_length = kK;
  history.gap_threshold_s = 1.5 / kRateHz;
  seedumi::HistoryBuilder builder(history);
  std::size_t i = 0;
  for (std::size_t t = 0; t < enc.size(); ++t) {
    seedumi::TimedEncoderReading reading;
    reading.t_s = static_cast<double>(t) / kRateHz;
    for (std::size_t j = 0; j < kJoints; ++j) reading.encoder_rad[j] = enc[t][j];
    const seedumi::HistoryFeatures& f = builder.push(reading);
    if (!f.warm) continue;
    float* row = x.row(i);
    for (std::size_t c = 0; c < width; ++c) row[c] = static_cast<float>(f.values[c]);
    for (std::size_t j = 0; j < kJoints; ++j) {
      const float e = enc[t][j];
      // A joint-local net cannot see the neighbour joint; give it a target it can represent.
      const float next = cross_joint ? enc[t][(j + 1) % kJoints] : 0.0f;
      const float closing = row[kJoints * (2 + kK) + j];
      y.at(i, j) = std::tanh(1.5f * e) + 0.3f * e * next + (closing > 0.5f ? -0.05f : 0.05f);
    }
    ++i;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_epochs = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100;
  const std::string dir = argc > 2 ? argv[2] : "/tmp/seedumi_learn_bench";
  const std::string layout = argc > 3 ? argv[3] : "joint-local";
  const std::string hidden_arg = argc > 4 ? argv[4] : "64,64";
  const std::size_t finetune_epochs = argc > 5 ? std::strtoul(argv[5], nullptr, 10) : 0;
  const std::size_t samples = 60000;
  const bool pose = layout == "joint-local-pose";
  const bool local = layout == "joint-local" || pose;
  if (!local && layout != "dense") {
    std::fprintf(stderr,
                 "learn_bench: layout '%s': expected joint-local, joint-local-pose or dense\n",
                 layout.c_str());
    return 2;
  }
  std::vector<std::size_t> hidden;
  for (std::size_t pos = 0; pos < hidden_arg.size();) {
    const std::size_t comma = std::min(hidden_arg.find(',', pos), hidden_arg.size());
    hidden.push_back(std::strtoul(hidden_arg.substr(pos, comma - pos).c_str(), nullptr, 10));
    pos = comma + 1;
  }

  Matrix x, y;
  make_data(samples, x, y, !local);

  MlpConfig config;
  config.shape = local ? MlpShape{MlpLayout::JointLocal, kJoints, pose ? kJoints : 0} : MlpShape{};
  config.context_training = ContextTraining::Frozen;
  config.hidden_sizes = hidden;
  config.batch_size = 256;
  config.max_epochs = max_epochs;
  config.patience_epochs = 5;
  config.seed = 1;
  TrainReport report;
  const auto t_train = Clock::now();
  const MlpRegressor model = MlpRegressor::train(x, y, config, {}, nullptr, &report);
  const double train_s = seconds_since(t_train);

  ArtifactMetadata meta;
  for (std::size_t j = 0; j < kJoints; ++j) meta.joint_order.push_back("j" + std::to_string(j));
  meta.history_length_k = kK;
  meta.input_layout = standard_input_layout(kJoints, kK);
  meta.training_episodes = {"synthetic"};
  meta.metrics = {{"best_val_mse_normalised", report.best_val_loss}};
  save_artifact(model, meta, dir);
  MappingModel rt = MappingModel::load(dir, {meta.joint_order, kK});

  // Inference: many calls over varying rows; report the median of 50 blocks of 1000 calls.
  std::vector<float> out(kJoints);
  std::vector<double> block_us;
  std::size_t failures = 0;
  for (std::size_t b = 0; b < 50; ++b) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < 1000; ++i)
      if (rt.infer(x.row((b * 1000 + i) % samples), out.data()) != InferStatus::Ok) ++failures;
    block_us.push_back(seconds_since(t0) * 1e6 / 1000.0);
  }
  std::sort(block_us.begin(), block_us.end());

  // The TorchScript forward on one row, for comparison with the preallocated path.
  Matrix one(1, x.cols);
  std::copy(x.row(0), x.row(0) + x.cols, one.data.begin());
  const auto t_jit = Clock::now();
  for (int i = 0; i < 2000; ++i) (void)rt.predict(one);
  const double jit_us = seconds_since(t_jit) * 1e6 / 2000.0;

  // Eq. 1 at paper scale: f and a forward model g of the same shape, 875 000 rows.
  double finetune_s = 0.0;
  std::size_t finetune_rows = 0;
  if (finetune_epochs > 0) {
    Matrix fx, fy;
    make_data(875000, fx, fy, !local);
    FineTuneData data;
    data.x_human = fx;
    data.q_replay = fy;
    data.e_human = Matrix(fx.rows, kJoints);
    data.g_context = Matrix(fx.rows, fx.cols - kJoints);
    for (std::size_t r = 0; r < fx.rows; ++r) {
      for (std::size_t j = 0; j < kJoints; ++j) data.e_human.at(r, j) = fx.at(r, j);
      for (std::size_t c = 0; c < data.g_context.cols; ++c)
        data.g_context.at(r, c) = fx.at(r, c + kJoints);
      data.episode.push_back(static_cast<std::uint32_t>(r / 3500));
    }
    // g: (q, h) -> e, fitted briefly on a slice (its quality does not change the timing).
    Matrix gx(20000, fx.cols), gy(20000, kJoints);
    for (std::size_t r = 0; r < gx.rows; ++r) {
      for (std::size_t j = 0; j < kJoints; ++j) gx.at(r, j) = fy.at(r, j);
      for (std::size_t c = kJoints; c < fx.cols; ++c) gx.at(r, c) = fx.at(r, c);
      for (std::size_t j = 0; j < kJoints; ++j) gy.at(r, j) = fx.at(r, j);
    }
    MlpConfig gc = config;
    gc.max_epochs = 2;
    gc.context_training = ContextTraining::Learned;
    const MlpRegressor g = MlpRegressor::train(gx, gy, gc);
    FineTuneConfig fc;
    fc.epochs = finetune_epochs;
    const auto t_ft = Clock::now();
    (void)fine_tune_mapping(model, g, data, fc);
    finetune_s = seconds_since(t_ft);
    finetune_rows = fx.rows;
  }

  std::string hidden_json;
  for (const std::size_t h : hidden)
    hidden_json += (hidden_json.empty() ? "" : ",") + std::to_string(h);
  std::printf(
      "{\"bench\":\"learn\",\"layout\":\"%s\",\"samples\":%zu,\"input_width\":%zu,"
      "\"joints\":%zu,\"k\":%zu,\"finetune_rows\":%zu,\"finetune_epochs\":%zu,"
      "\"finetune_s\":%.1f,"
      "\"hidden\":[%s],\"train_s\":%.2f,\"epochs_run\":%zu,\"best_epoch\":%zu,"
      "\"stop\":\"%s\",\"best_val_mse_normalised\":%.6f,\"infer_us_median\":%.2f,"
      "\"infer_us_p90_block\":%.2f,\"torchscript_forward_us\":%.2f,\"infer_failures\":%zu}\n",
      layout.c_str(), samples, x.cols, kJoints, kK, finetune_rows, finetune_epochs, finetune_s,
      hidden_json.c_str(), train_s, report.epochs_run, report.best_epoch,
      report.stop == TrainStop::EarlyStopping ? "early_stopping"
      : report.stop == TrainStop::Cancelled   ? "cancelled"
                                              : "max_epochs",
      report.best_val_loss, block_us[block_us.size() / 2], block_us[block_us.size() * 9 / 10],
      jit_us, failures);
  return failures == 0 ? 0 : 1;
}
