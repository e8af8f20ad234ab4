// load_mlp_regressor: metadata through MappingModel::load, weights from model.pt's buffers.
#include "core/learn/artifact_regressor.hpp"

#include <torch/script.h>

#include <string>
#include <vector>

#include "core/errors.hpp"

namespace seedumi::learn {

MlpRegressor load_mlp_regressor(const std::filesystem::path& folder,
                                const ArtifactExpectation& expected) {
  // Validates both files, the joint order and K; what is left to read is the weights.
  const ArtifactMetadata metadata = MappingModel::load(folder, expected).metadata();
  const std::filesystem::path model_path = folder / kModelFileName;
  std::vector<DenseLayer> layers;
  try {
    torch::jit::Module module = torch::jit::load(model_path.string());
    const std::int64_t layer_count = module.attr("layer_count").toInt();
    for (std::int64_t i = 0; i < layer_count; ++i) {
      // [out, in] row-major, as torch.nn.Linear and DenseLayer store it.
      const torch::Tensor w =
          module.attr("w" + std::to_string(i)).toTensor().to(torch::kFloat32).contiguous();
      const torch::Tensor b =
          module.attr("b" + std::to_string(i)).toTensor().to(torch::kFloat32).contiguous();
      if (w.dim() != 2 || b.dim() != 1 || b.size(0) != w.size(0))
        throw FormatError("mapping model: " + model_path.string() + ": layer " + std::to_string(i) +
                          " has inconsistent weight and bias shapes");
      DenseLayer layer;
      layer.out = static_cast<std::size_t>(w.size(0));
      layer.in = static_cast<std::size_t>(w.size(1));
      layer.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
      layer.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
      layers.push_back(std::move(layer));
    }
  } catch (const c10::Error& e) {
    throw FormatError("mapping model: cannot read the weights of " + model_path.string() + ": " +
                      e.what_without_backtrace() + "; re-export the model");
  }
  try {
    return MlpRegressor(metadata.normalisation, std::move(layers), metadata.shape);
  } catch (const ConfigError& e) {
    throw FormatError("mapping model: " + model_path.string() +
                      ": the weights do not fit metadata.json (" + e.what() + ")");
  }
}

}  // namespace seedumi::learn
