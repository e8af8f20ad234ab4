#pragma once
// Internal to core/learn: the MLP forward pass on tensors, shared by training, prediction and
// export so that all three run the very same ATen ops (bit-identical outputs). Includes torch:
// never include this from a public header.
#include <dlfcn.h>
#include <torch/torch.h>

#include <vector>

#include "core/learn/mlp_regressor.hpp"

namespace seedumi::learn::detail {

struct TorchMlp {
  MlpShape shape;
  torch::Tensor in_mean, in_std, out_mean, out_std;  // 1-D
  std::vector<torch::Tensor> weights;                // [out, in]
  std::vector<torch::Tensor> biases;                 // [out]
};

// One compute thread per process: on 2 shared cores more threads were slower per CPU second.
// torch::set_num_threads does not reach Debian's OpenBLAS (it ran 2 threads, +50% CPU time for
// -13% wall time), so set it too when the symbol is there; results are identical either way.
inline void use_one_thread() {
  torch::set_num_threads(1);
  using SetThreads = void (*)(int);
  if (void* sym = dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))
    reinterpret_cast<SetThreads>(sym)(1);
}

inline torch::Tensor to_tensor(const std::vector<float>& v) {
  return torch::from_blob(const_cast<float*>(v.data()), {static_cast<long>(v.size())},
                          torch::kFloat32)
      .clone();
}

inline std::vector<float> to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  const float* p = c.data_ptr<float>();
  return std::vector<float>(p, p + c.numel());
}

// [B, F*G] feature-major -> [B, G, F+G+C]: each joint's own features, its one-hot id, then the
// first C input columns (the pose context, the same for every joint).
inline torch::Tensor joint_local_input(const torch::Tensor& h, long groups, long context) {
  const long batch = h.size(0);
  const torch::Tensor own = h.reshape({batch, h.size(1) / groups, groups}).transpose(1, 2);
  const torch::Tensor id = torch::eye(groups, h.options()).expand({batch, groups, groups});
  if (context == 0) return torch::cat({own, id}, 2);
  const torch::Tensor ctx = h.slice(1, 0, context).unsqueeze(1).expand({batch, groups, context});
  return torch::cat({own, id, ctx}, 2);
}

// Hidden layers are ReLU, the last one linear; operates in normalised units.
inline torch::Tensor forward_normalised(const MlpShape& shape,
                                        const std::vector<torch::Tensor>& weights,
                                        const std::vector<torch::Tensor>& biases, torch::Tensor h) {
  const long batch = h.size(0);
  const bool local = shape.layout == MlpLayout::JointLocal;
  if (local)
    h = joint_local_input(h, static_cast<long>(shape.groups),
                          static_cast<long>(shape.context_width));
  for (std::size_t i = 0; i < weights.size(); ++i) {
    h = torch::linear(h, weights[i], biases[i]);
    if (i + 1 < weights.size()) h = torch::relu(h);
  }
  return local ? h.reshape({batch, -1}) : h;  // [B, G, o] -> [B, G*o], joint-major
}

// Raw units in, raw units out: exactly the ops of the exported TorchScript forward().
inline torch::Tensor forward_raw(const TorchMlp& m, const torch::Tensor& x) {
  const torch::Tensor h = (x - m.in_mean) / m.in_std;
  return forward_normalised(m.shape, m.weights, m.biases, h) * m.out_std + m.out_mean;
}

inline TorchMlp to_torch(const MlpRegressor& model) {
  TorchMlp m;
  m.shape = model.shape();
  const Normalisation& n = model.normalisation();
  m.in_mean = to_tensor(n.input_mean);
  m.in_std = to_tensor(n.input_std);
  m.out_mean = to_tensor(n.output_mean);
  m.out_std = to_tensor(n.output_std);
  for (const DenseLayer& layer : model.layers()) {
    m.weights.push_back(to_tensor(layer.weight)
                            .reshape({static_cast<long>(layer.out), static_cast<long>(layer.in)}));
    m.biases.push_back(to_tensor(layer.bias));
  }
  return m;
}

inline torch::Tensor matrix_to_tensor(const Matrix& x) {
  return torch::from_blob(const_cast<float*>(x.data.data()),
                          {static_cast<long>(x.rows), static_cast<long>(x.cols)}, torch::kFloat32)
      .clone();
}

inline Matrix tensor_to_matrix(const torch::Tensor& t) {
  Matrix out(static_cast<std::size_t>(t.size(0)), static_cast<std::size_t>(t.size(1)));
  out.data = to_vector(t);
  return out;
}

}  // namespace seedumi::learn::detail
