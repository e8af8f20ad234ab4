#pragma once
// An MlpRegressor back from a mapping artifact folder (model.pt + metadata.json), so a saved
// f_θ can be trained further (M.2 fine-tuning in a later process). Torch-free header.
#include <filesystem>

#include "core/learn/mapping_model.hpp"
#include "core/learn/mlp_regressor.hpp"

namespace seedumi::learn {

// Checks the artifact as MappingModel::load does (IoError, FormatError, ConfigError, each naming
// the file), then rebuilds the regressor from the metadata's normalisation and shape and the
// TorchScript module's weight buffers w0, b0, w1, b1, ... Predictions are bit-identical to the
// regressor that was saved.
MlpRegressor load_mlp_regressor(const std::filesystem::path& folder,
                                const ArtifactExpectation& expected);

}  // namespace seedumi::learn
