// MLP training (Adam + MSE, early stopping on a held-out split) and batch prediction.
#include "core/learn/mlp_regressor.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "core/errors.hpp"
#include "core/learn/torch_mlp.hpp"

namespace seedumi::learn {
namespace {

// Below this a feature is treated as constant: dividing by ~0 would blow up its noise.
constexpr double kMinStd = 1e-6;

void check_matrix(const Matrix& m, const char* what) {
  if (m.rows == 0 || m.cols == 0 || m.data.size() != m.rows * m.cols)
    throw ConfigError(std::string("MLP training: ") + what + " matrix is empty or its data size (" +
                      std::to_string(m.data.size()) + ") is not rows*cols (" +
                      std::to_string(m.rows) + "*" + std::to_string(m.cols) + ")");
  for (std::size_t i = 0; i < m.data.size(); ++i)
    if (!std::isfinite(m.data[i]))
      throw ConfigError(std::string("MLP training: ") + what + " has a non-finite value at row " +
                        std::to_string(i / m.cols) + ", column " + std::to_string(i % m.cols) +
                        "; clean the data set first");
}

void column_stats(const Matrix& m, const std::vector<std::size_t>& rows, std::vector<float>& mean,
                  std::vector<float>& stdev) {
  std::vector<double> sum(m.cols, 0.0), sum_sq(m.cols, 0.0);
  for (const std::size_t r : rows)
    for (std::size_t c = 0; c < m.cols; ++c) {
      const double v = m.at(r, c);
      sum[c] += v;
      sum_sq[c] += v * v;
    }
  mean.assign(m.cols, 0.0f);
  stdev.assign(m.cols, 1.0f);
  const double n = static_cast<double>(rows.size());
  for (std::size_t c = 0; c < m.cols; ++c) {
    const double mu = sum[c] / n;
    const double var = std::max(0.0, sum_sq[c] / n - mu * mu);
    mean[c] = static_cast<float>(mu);
    const double sd = std::sqrt(var);
    stdev[c] = sd < kMinStd ? 1.0f : static_cast<float>(sd);
  }
}

torch::Tensor gather_normalised(const Matrix& m, const std::vector<std::size_t>& rows,
                                const std::vector<float>& mean, const std::vector<float>& stdev) {
  torch::Tensor t = torch::empty({static_cast<long>(rows.size()), static_cast<long>(m.cols)});
  float* out = t.data_ptr<float>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < m.cols; ++c)
      out[i * m.cols + c] = (m.at(rows[i], c) - mean[c]) / stdev[c];
  return t;
}

double evaluate(const MlpShape& shape, const std::vector<torch::Tensor>& w,
                const std::vector<torch::Tensor>& b, const torch::Tensor& x,
                const torch::Tensor& y) {
  torch::NoGradGuard no_grad;
  return torch::mse_loss(detail::forward_normalised(shape, w, b, x), y).item<double>();
}

std::size_t local_groups(const MlpShape& shape) {
  return shape.layout == MlpLayout::JointLocal ? shape.groups : 1;
}

}  // namespace

MlpRegressor::MlpRegressor(Normalisation normalisation, std::vector<DenseLayer> layers,
                           MlpShape shape)
    : normalisation_(std::move(normalisation)), layers_(std::move(layers)), shape_(shape) {
  if (layers_.empty()) throw ConfigError("MlpRegressor: at least one layer is required");
  if (shape_.layout == MlpLayout::JointLocal &&
      (shape_.groups == 0 || layers_.front().in <= shape_.groups + shape_.context_width))
    throw ConfigError("MlpRegressor: a joint-local first layer takes its features plus " +
                      std::to_string(shape_.groups) + " one-hot and " +
                      std::to_string(shape_.context_width) + " context inputs");
  if (shape_.layout == MlpLayout::Dense && shape_.context_width != 0)
    throw ConfigError("MlpRegressor: a dense net sees the whole input; it takes no context");
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const DenseLayer& l = layers_[i];
    if (l.weight.size() != l.in * l.out || l.bias.size() != l.out ||
        (i > 0 && l.in != layers_[i - 1].out))
      throw ConfigError("MlpRegressor: layer " + std::to_string(i) + " has inconsistent shapes");
  }
  if (normalisation_.input_mean.size() != input_size() ||
      normalisation_.input_std.size() != input_size() ||
      normalisation_.output_mean.size() != output_size() ||
      normalisation_.output_std.size() != output_size())
    throw ConfigError("MlpRegressor: normalisation sizes do not match the layer shapes");
}

std::size_t MlpRegressor::input_size() const {
  if (shape_.layout == MlpLayout::JointLocal)
    return (layers_.front().in - shape_.groups - shape_.context_width) * shape_.groups;
  return layers_.front().in;
}
std::size_t MlpRegressor::output_size() const {
  return layers_.back().out * local_groups(shape_);
}

Matrix MlpRegressor::predict(const Matrix& x) const {
  if (x.cols != input_size() || x.data.size() != x.rows * x.cols)
    throw ConfigError("MlpRegressor::predict: input has " + std::to_string(x.cols) +
                      " columns, the model expects " + std::to_string(input_size()));
  if (x.rows == 0) return Matrix(0, output_size());
  torch::NoGradGuard no_grad;
  const detail::TorchMlp m = detail::to_torch(*this);
  return detail::tensor_to_matrix(detail::forward_raw(m, detail::matrix_to_tensor(x)));
}

double MlpRegressor::mse(const Matrix& x, const Matrix& y) const {
  const Matrix p = predict(x);
  if (y.rows != p.rows || y.cols != p.cols)
    throw ConfigError("MlpRegressor::mse: target shape does not match the prediction");
  double sum = 0.0;
  for (std::size_t i = 0; i < p.data.size(); ++i) {
    const double d = static_cast<double>(p.data[i]) - y.data[i];
    sum += d * d;
  }
  return sum / static_cast<double>(p.data.size());
}

MlpRegressor MlpRegressor::train(const Matrix& x, const Matrix& y, const MlpConfig& config,
                                 const ProgressCallback& progress, const std::atomic<bool>* cancel,
                                 TrainReport* report) {
  check_matrix(x, "input");
  check_matrix(y, "target");
  if (x.rows != y.rows)
    throw ConfigError("MLP training: input has " + std::to_string(x.rows) + " rows, target has " +
                      std::to_string(y.rows));
  if (config.batch_size == 0 || config.max_epochs == 0 || config.learning_rate <= 0.0 ||
      !(config.validation_fraction > 0.0 && config.validation_fraction < 1.0))
    throw ConfigError(
        "MLP training: batch_size and max_epochs must be > 0, learning_rate > 0 and "
        "validation_fraction in (0, 1)");
  for (const std::size_t h : config.hidden_sizes)
    if (h == 0) throw ConfigError("MLP training: hidden layer sizes must be > 0");
  const std::size_t groups = local_groups(config.shape);
  if (groups == 0 || x.cols % groups != 0 || y.cols % groups != 0)
    throw ConfigError("MLP training: a joint-local net over " + std::to_string(groups) +
                      " joints needs input (" + std::to_string(x.cols) + ") and target (" +
                      std::to_string(y.cols) + ") widths divisible by the joint count");
  const std::size_t context =
      config.shape.layout == MlpLayout::JointLocal ? config.shape.context_width : 0;
  if (config.shape.context_width > x.cols ||
      (config.shape.layout == MlpLayout::Dense && config.shape.context_width != 0))
    throw ConfigError("MLP training: a pose context of " +
                      std::to_string(config.shape.context_width) +
                      " columns needs a joint-local net over at least that many inputs");
  const auto val_rows = static_cast<std::size_t>(
      std::llround(config.validation_fraction * static_cast<double>(x.rows)));
  if (val_rows == 0 || val_rows >= x.rows)
    throw ConfigError("MLP training: " + std::to_string(x.rows) +
                      " rows are too few for a validation split of " +
                      std::to_string(config.validation_fraction));

  detail::use_one_thread();
  torch::manual_seed(config.seed);
  std::mt19937_64 rng(config.seed);

  std::vector<std::size_t> order(x.rows);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  const std::vector<std::size_t> val_idx(order.end() - static_cast<long>(val_rows), order.end());
  const std::vector<std::size_t> train_idx(order.begin(),
                                           order.end() - static_cast<long>(val_rows));

  Normalisation norm;
  column_stats(x, train_idx, norm.input_mean, norm.input_std);
  column_stats(y, train_idx, norm.output_mean, norm.output_std);
  const torch::Tensor x_train = gather_normalised(x, train_idx, norm.input_mean, norm.input_std);
  const torch::Tensor y_train = gather_normalised(y, train_idx, norm.output_mean, norm.output_std);
  const torch::Tensor x_val = gather_normalised(x, val_idx, norm.input_mean, norm.input_std);
  const torch::Tensor y_val = gather_normalised(y, val_idx, norm.output_mean, norm.output_std);

  // torch.nn.Linear's default init: U(-1/sqrt(in), 1/sqrt(in)) for weights and biases.
  const bool local = config.shape.layout == MlpLayout::JointLocal;
  std::vector<std::size_t> sizes{local ? x.cols / groups + groups + context : x.cols};
  sizes.insert(sizes.end(), config.hidden_sizes.begin(), config.hidden_sizes.end());
  sizes.push_back(y.cols / groups);
  std::vector<torch::Tensor> weights, biases;
  std::vector<torch::Tensor> params;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes[i]));
    weights.push_back(torch::empty({static_cast<long>(sizes[i + 1]), static_cast<long>(sizes[i])})
                          .uniform_(-bound, bound)
                          .requires_grad_(true));
    biases.push_back(torch::empty({static_cast<long>(sizes[i + 1])})
                         .uniform_(-bound, bound)
                         .requires_grad_(true));
    params.push_back(weights.back());
    params.push_back(biases.back());
  }
  // The context columns of the first layer: the last `context` inputs of each joint's row.
  const bool frozen_context = context > 0 && config.context_training == ContextTraining::Frozen;
  auto context_columns = [&](const torch::Tensor& t) {
    return t.slice(1, static_cast<long>(sizes[0] - context), static_cast<long>(sizes[0]));
  };
  if (frozen_context) {
    torch::NoGradGuard no_grad;
    context_columns(weights[0]).zero_();
  }
  torch::optim::Adam optimizer(params, torch::optim::AdamOptions(config.learning_rate));

  TrainReport rep;
  rep.train_rows = train_idx.size();
  rep.val_rows = val_idx.size();
  std::vector<torch::Tensor> best_w, best_b;
  auto snapshot = [&] {
    best_w.clear();
    best_b.clear();
    for (const auto& w : weights) best_w.push_back(w.detach().clone());
    for (const auto& b : biases) best_b.push_back(b.detach().clone());
  };
  snapshot();
  rep.best_val_loss = evaluate(config.shape, weights, biases, x_val, y_val);
  std::size_t epochs_without_progress = 0;
  const long n_train = static_cast<long>(train_idx.size());
  const long batch = static_cast<long>(config.batch_size);
  bool cancelled = false;

  for (std::size_t epoch = 1; epoch <= config.max_epochs && !cancelled; ++epoch) {
    const torch::Tensor perm = torch::randperm(n_train, torch::kLong);
    double loss_sum = 0.0;
    long seen = 0;
    for (long start = 0; start < n_train; start += batch) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
        cancelled = true;
        break;
      }
      const torch::Tensor idx = perm.slice(0, start, std::min(start + batch, n_train));
      const torch::Tensor xb = x_train.index_select(0, idx);
      const torch::Tensor yb = y_train.index_select(0, idx);
      optimizer.zero_grad();
      const torch::Tensor loss =
          torch::mse_loss(detail::forward_normalised(config.shape, weights, biases, xb), yb);
      loss.backward();
      // Zero gradient keeps Adam's moments, and so the weights, at zero.
      if (frozen_context) context_columns(weights[0].grad()).zero_();
      optimizer.step();
      loss_sum += loss.item<double>() * static_cast<double>(idx.size(0));
      seen += idx.size(0);
    }
    if (cancelled) break;
    TrainProgress p;
    p.epoch = epoch;
    p.train_loss = loss_sum / static_cast<double>(seen);
    p.val_loss = evaluate(config.shape, weights, biases, x_val, y_val);
    rep.history.push_back(p);
    rep.epochs_run = epoch;
    if (progress) progress(p);
    if (p.val_loss < rep.best_val_loss * (1.0 - config.min_improvement)) {
      rep.best_val_loss = p.val_loss;
      rep.best_epoch = epoch;
      epochs_without_progress = 0;
      snapshot();
    } else if (++epochs_without_progress >= config.patience_epochs) {
      rep.stop = TrainStop::EarlyStopping;
      break;
    }
  }
  if (cancelled) rep.stop = TrainStop::Cancelled;

  std::vector<DenseLayer> layers;
  for (std::size_t i = 0; i < best_w.size(); ++i) {
    DenseLayer l;
    l.in = sizes[i];
    l.out = sizes[i + 1];
    l.weight = detail::to_vector(best_w[i]);
    l.bias = detail::to_vector(best_b[i]);
    layers.push_back(std::move(l));
  }
  if (report != nullptr) *report = rep;
  return MlpRegressor(std::move(norm), std::move(layers), config.shape);
}

}  // namespace seedumi::learn
