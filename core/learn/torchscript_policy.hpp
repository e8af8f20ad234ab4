#pragma once
// A policy exported with torch.jit (ACT, Diffusion Policy, ...), run in
// process on the CPU with libtorch. Torch-free header (core/learn/CMakeLists.txt).
//
// The module's expected signature (docs/POLICY.md):
//   forward(image: Tensor[1, 3, H, W] float32 RGB in [0, 1],
//           state: Tensor[1, S] float32, normalised)
//       -> Tensor[1, T, A] (or [T, A]) float32 actions, normalised
// H x W is the dataset's image size, S its state width, A its action width, T
// the chunk length. Normalisation is the dataset's, from its LeRobot
// meta/stats.json ("observation.state" and "action" mean / std), as LeRobot's
// MEAN_STD mode: x_n = (x - mean) / (std + 1e-8), and back a = a_n * (std + 1e-8) + mean.
// Images are only scaled to [0, 1]; a module that wants ImageNet statistics
// applies them itself (most exported ACT / DP modules do, inside forward).
#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "core/policy/policy.hpp"

namespace seedumi {

struct MeanStd {
  std::vector<double> mean;
  std::vector<double> std;
};

struct PolicyNormalization {
  MeanStd state;
  MeanStd action;
};

// "observation.state" and "action" of a LeRobot meta/stats.json. IoError for a
// missing file, FormatError naming the key for anything missing or of the wrong size.
PolicyNormalization read_lerobot_stats(const std::filesystem::path& stats_json);

class TorchScriptPolicy final : public Policy {
 public:
  // IoError / FormatError when the module does not load (the file and torch's reason).
  TorchScriptPolicy(const std::filesystem::path& module_file, PolicyNormalization normalization);
  ~TorchScriptPolicy() override;

  const PolicyMetadata& metadata() const override { return metadata_; }
  // PolicyError(BadObservation) when the state does not match the stats;
  // PolicyError(Protocol) when the module fails or returns another shape.
  PolicyReply infer(const PolicyObservation& observation) override;
  void reset() override {}

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PolicyMetadata metadata_;
};

}  // namespace seedumi
