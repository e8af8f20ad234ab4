#pragma once
// MLP regressor x in R^n -> y in R^m for the encoder-to-command mapping (paper §4, M.1).
// Plain C++ types only: libtorch stays inside mlp_regressor.cpp, so users of this header do
// not pay its ~20 s / 1.4 GB compile cost.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace seedumi::learn {

// Row-major float matrix: element (r, c) is data[r * cols + c].
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<float> data;

  Matrix() = default;
  Matrix(std::size_t row_count, std::size_t col_count)
      : rows(row_count), cols(col_count), data(row_count * col_count, 0.0f) {}
  float& at(std::size_t r, std::size_t c) { return data[r * cols + c]; }
  float at(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
  const float* row(std::size_t r) const { return data.data() + r * cols; }
  float* row(std::size_t r) { return data.data() + r * cols; }
};

// Per-feature affine normalisation, computed on the training split and stored with the model.
struct Normalisation {
  std::vector<float> input_mean;
  std::vector<float> input_std;
  std::vector<float> output_mean;
  std::vector<float> output_std;
};

// How the network reads its input.
//  Dense: one MLP over the whole input vector, all outputs at once.
//  JointLocal: the input is feature-major, [feature 0 of joints 0..G-1 | feature 1 of ... ]
//    (the history layout of core/mapping/history.hpp), and one MLP shared by all G joints maps
//    joint j's own F features plus a one-hot joint id to joint j's outputs. Each exoskeleton
//    encoder measures one joint, so this is the physical structure; a dense net instead learns
//    cross-joint cues from babbling (which sweeps one joint at a time) that do not hold in whole-
//    hand grasps, and replays them with ~10x the error of a per-joint polynomial.
enum class MlpLayout : std::uint8_t { Dense = 0, JointLocal };

struct MlpShape {
  MlpLayout layout = MlpLayout::Dense;
  std::size_t groups = 1;  // JointLocal: joints sharing the net (input and output divisible by it)
  // JointLocal: the first context_width input columns (for f the 20 current encoders, for g the
  // 20 commands: the whole-hand pose) are appended to every joint's row, after the one-hot id.
  // Under contact the pose says which object the hand closes on, and so how far each joint is
  // pushed back (contact-physics.md); a purely joint-local net can only learn the average.
  std::size_t context_width = 0;
};

// Whether training may use the pose context of a JointLocal net. Frozen keeps its weights at zero
// (the net is exactly joint-local): M.1 babbling sweeps one joint at a time, so any cross-joint
// cue learned there is spurious. Fine-tuning on whole-hand paired replays then learns them.
enum class ContextTraining : std::uint8_t { Frozen = 0, Learned };

struct MlpConfig {
  MlpShape shape;
  ContextTraining context_training = ContextTraining::Learned;
  std::vector<std::size_t> hidden_sizes{256, 256};
  double learning_rate = 1e-3;
  std::size_t batch_size = 256;
  std::size_t max_epochs = 200;
  std::size_t patience_epochs = 10;  // stop after this many epochs without improvement
  double min_improvement = 1e-6;     // relative drop of val loss that counts as progress
  double validation_fraction = 0.2;  // held out from a seeded shuffle of the rows
  std::uint64_t seed = 1;
};

struct TrainProgress {
  std::size_t epoch = 0;    // 1-based
  double train_loss = 0.0;  // MSE in normalised output units
  double val_loss = 0.0;    // MSE in normalised output units
};

enum class TrainStop { MaxEpochs = 0, EarlyStopping, Cancelled };

struct TrainReport {
  TrainStop stop = TrainStop::MaxEpochs;
  std::size_t epochs_run = 0;
  std::size_t best_epoch = 0;  // the weights kept are this epoch's
  double best_val_loss = 0.0;  // normalised units
  std::size_t train_rows = 0;
  std::size_t val_rows = 0;
  std::vector<TrainProgress> history;
};

using ProgressCallback = std::function<void(const TrainProgress&)>;

// Weights of one dense layer, row-major [out x in], as torch.nn.Linear stores them.
struct DenseLayer {
  std::size_t in = 0;
  std::size_t out = 0;
  std::vector<float> weight;
  std::vector<float> bias;
};

// A trained MLP: ReLU hidden layers, linear output, normalisation folded around it.
class MlpRegressor {
 public:
  // For JointLocal the first layer takes F + groups + context_width inputs (own features, one-hot
  // id, pose context) and the last one gives outputs/groups values per joint.
  MlpRegressor(Normalisation normalisation, std::vector<DenseLayer> layers, MlpShape shape = {});

  // Throws ConfigError on shape mismatches, non-finite data or too few rows for the split.
  // `cancel` (optional) is polled between batches; a cancelled run keeps its best weights.
  static MlpRegressor train(const Matrix& x, const Matrix& y, const MlpConfig& config,
                            const ProgressCallback& progress = {},
                            const std::atomic<bool>* cancel = nullptr,
                            TrainReport* report = nullptr);

  std::size_t input_size() const;
  std::size_t output_size() const;
  Matrix predict(const Matrix& x) const;               // raw units in, raw units out
  double mse(const Matrix& x, const Matrix& y) const;  // raw units

  const Normalisation& normalisation() const { return normalisation_; }
  const std::vector<DenseLayer>& layers() const { return layers_; }
  const MlpShape& shape() const { return shape_; }

 private:
  Normalisation normalisation_;
  std::vector<DenseLayer> layers_;
  MlpShape shape_;
};

}  // namespace seedumi::learn
