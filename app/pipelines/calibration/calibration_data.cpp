// Learner configuration and matrix plumbing of the calibration stages (see calibration_data.hpp).
#include "app/pipelines/calibration/calibration_data.hpp"

#include "core/hand/hand_layout.hpp"

namespace seedumi::calibration_detail {

void append_row(Matrix& m, const float* values, std::size_t count) {
  if (m.cols == 0) m.cols = count;
  m.data.insert(m.data.end(), values, values + count);
  ++m.rows;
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
