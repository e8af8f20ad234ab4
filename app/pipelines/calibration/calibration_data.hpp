#pragma once
// Internal to app/pipelines/calibration: the learners' configuration and matrix plumbing the
// catalog stages share.
#include <cstdint>
#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/learn/mlp_regressor.hpp"

namespace seedumi::calibration_detail {

using learn::Matrix;

void append_row(Matrix& m, const float* values, std::size_t count);

// context: PoseContext::Pose gives a joint-local net the first kJointCount inputs as context;
// training says whether fitting may use it (see learn::ContextTraining).
learn::MlpConfig mlp_config(learn::MlpLayout layout, PoseContext context,
                            learn::ContextTraining training, const std::vector<std::size_t>& hidden,
                            std::size_t epochs, std::uint64_t seed);

}  // namespace seedumi::calibration_detail
