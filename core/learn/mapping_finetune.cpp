// Eq. 1 fine-tuning loop: gradients flow through the frozen g into f's weights only.
#include "core/learn/mapping_finetune.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "core/errors.hpp"
#include "core/learn/torch_mlp.hpp"

namespace seedumi::learn {
namespace {

void check(const Matrix& m, std::size_t rows, std::size_t cols, const char* what) {
  if (m.rows != rows || m.cols != cols || m.data.size() != rows * cols)
    throw ConfigError(std::string("fine_tune_mapping: ") + what + " is " + std::to_string(m.rows) +
                      "x" + std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" +
                      std::to_string(cols));
  for (const float v : m.data)
    if (!std::isfinite(v))
      throw ConfigError(std::string("fine_tune_mapping: ") + what + " has a non-finite value");
}

}  // namespace

MlpRegressor fine_tune_mapping(const MlpRegressor& f, const MlpRegressor& g,
                               const FineTuneData& data, const FineTuneConfig& config,
                               const std::function<void(const FineTuneProgress&)>& progress,
                               const std::atomic<bool>* cancel, FineTuneReport* report) {
  const std::size_t rows = data.x_human.rows;
  if (rows < 2) throw ConfigError("fine_tune_mapping: need at least 2 rows of paired data");
  check(data.x_human, rows, f.input_size(), "x_human");
  check(data.q_replay, rows, f.output_size(), "q_replay");
  check(data.e_human, rows, g.output_size(), "e_human");
  if (f.output_size() + data.g_context.cols != g.input_size())
    throw ConfigError("fine_tune_mapping: g takes " + std::to_string(g.input_size()) +
                      " inputs but f outputs " + std::to_string(f.output_size()) +
                      " and g_context has " + std::to_string(data.g_context.cols) + " columns");
  if (data.g_context.cols > 0) check(data.g_context, rows, data.g_context.cols, "g_context");
  if (data.episode.size() != rows)
    throw ConfigError("fine_tune_mapping: episode ids must have one entry per row");
  if (config.window_rows < 2 || config.epochs == 0 || config.learning_rate <= 0.0 ||
      config.beta < 0.0 || config.lambda < 0.0)
    throw ConfigError(
        "fine_tune_mapping: window_rows >= 2, epochs > 0, learning_rate > 0, beta and lambda >= 0");

  detail::use_one_thread();
  torch::manual_seed(config.seed);
  std::mt19937_64 rng(config.seed);

  detail::TorchMlp fm = detail::to_torch(f);
  const detail::TorchMlp gm = detail::to_torch(g);  // frozen: no requires_grad
  std::vector<torch::Tensor> params;
  for (auto& w : fm.weights) params.push_back(w.requires_grad_(true));
  for (auto& b : fm.biases) params.push_back(b.requires_grad_(true));
  torch::optim::Adam optimizer(params, torch::optim::AdamOptions(config.learning_rate));

  const torch::Tensor x = detail::matrix_to_tensor(data.x_human);
  const torch::Tensor e = detail::matrix_to_tensor(data.e_human);
  const torch::Tensor q = detail::matrix_to_tensor(data.q_replay);
  const torch::Tensor ctx = data.g_context.cols > 0 ? detail::matrix_to_tensor(data.g_context)
                                                    : torch::zeros({static_cast<long>(rows), 0});
  // same_episode[i] = 1 when rows i and i+1 are consecutive steps of one episode.
  torch::Tensor same_episode = torch::zeros({static_cast<long>(rows - 1), 1});
  for (std::size_t i = 0; i + 1 < rows; ++i)
    same_episode[static_cast<long>(i)][0] = data.episode[i] == data.episode[i + 1] ? 1.0f : 0.0f;

  std::vector<std::size_t> starts;
  for (std::size_t s = 0; s < rows; s += config.window_rows) starts.push_back(s);

  FineTuneReport rep;
  for (std::size_t epoch = 1; epoch <= config.epochs; ++epoch) {
    std::shuffle(starts.begin(), starts.end(), rng);
    FineTuneProgress p;
    p.epoch = epoch;
    std::size_t windows = 0;
    for (const std::size_t s : starts) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
        rep.cancelled = true;
        break;
      }
      const long a = static_cast<long>(s);
      const long b = static_cast<long>(std::min(rows, s + config.window_rows));
      const torch::Tensor cmd = detail::forward_raw(fm, x.slice(0, a, b));
      const torch::Tensor e_pred =
          detail::forward_raw(gm, torch::cat({cmd, ctx.slice(0, a, b)}, 1));
      const torch::Tensor forward_term = (e_pred - e.slice(0, a, b)).pow(2).sum(1).mean();
      const torch::Tensor replay_term = (cmd - q.slice(0, a, b)).pow(2).sum(1).mean();
      torch::Tensor smooth_term = torch::zeros({});
      if (b - a >= 2) {
        const torch::Tensor mask = same_episode.slice(0, a, b - 1);
        const torch::Tensor diff = cmd.slice(0, 1) - cmd.slice(0, 0, b - a - 1);
        smooth_term = (diff.pow(2) * mask).sum() / mask.sum().clamp_min(1.0);
      }
      const torch::Tensor loss =
          forward_term + config.beta * replay_term + config.lambda * smooth_term;
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
      p.total += loss.item<double>();
      p.forward_term += forward_term.item<double>();
      p.replay_term += replay_term.item<double>();
      p.smooth_term += smooth_term.item<double>();
      ++windows;
    }
    if (windows > 0) {
      const double n = static_cast<double>(windows);
      p.total /= n;
      p.forward_term /= n;
      p.replay_term /= n;
      p.smooth_term /= n;
      rep.history.push_back(p);
      if (progress) progress(p);
    }
    if (rep.cancelled) break;
  }

  std::vector<DenseLayer> layers = f.layers();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    layers[i].weight = detail::to_vector(fm.weights[i].detach());
    layers[i].bias = detail::to_vector(fm.biases[i].detach());
  }
  if (report != nullptr) *report = rep;
  return MlpRegressor(f.normalisation(), std::move(layers), f.shape());
}

}  // namespace seedumi::learn
