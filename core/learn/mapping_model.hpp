#pragma once
// The encoder-to-command mapping as an artifact folder (model.pt + metadata.json) and its
// real-time inference. No torch in this header: the runtime state is behind a pimpl.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/history.hpp"

namespace seedumi::learn {

// 2: adds the network layout (dense or joint-local); version 1 artifacts load as dense.
// 3: adds the joint-local pose context (architecture.context_width); older ones load with none.
inline constexpr int kArtifactVersion = 3;
inline constexpr const char* kModelFileName = "model.pt";
inline constexpr const char* kMetadataFileName = "metadata.json";

// A named slice of the input vector, in order (e.g. encoders 20, history 160, ...).
struct InputSegment {
  std::string name;
  std::size_t width = 0;
};

struct ArtifactMetadata {
  std::vector<std::string> joint_order;    // output order, one name per command
  std::size_t history_length_k = 0;        // K previous encoder readings in the input
  std::vector<InputSegment> input_layout;  // widths sum to the model's input size
  std::vector<std::string> training_episodes;
  std::vector<std::pair<std::string, double>> metrics;  // e.g. {"val_mse_rad2", 1e-4}
  int version = kArtifactVersion;
  std::string created_utc;      // ISO 8601; filled by save_artifact when empty
  Normalisation normalisation;  // filled by save_artifact from the model
  MlpShape shape;               // filled by save_artifact from the model
};

// The standard M.1 layout: current encoders, K previous readings, velocities, direction bits;
// then, with a memory, its segments (kContactOnsetSegments, joint_count wide each), the order
// HistoryBuilder writes them in.
std::vector<InputSegment> standard_input_layout(std::size_t joint_count, std::size_t k,
                                                HistoryMemory memory = HistoryMemory::Off);

// The memory whose standard layout `layout` is, so a consumer builds the features the model
// was trained on. ConfigError naming `where` (the metadata file) and the first segment that
// differs when the layout is no standard one this build knows.
HistoryMemory history_memory_of_layout(const std::vector<InputSegment>& layout,
                                       std::size_t joint_count, std::size_t k,
                                       const std::string& where);

// Writes folder/model.pt (TorchScript, raw in -> raw out) and folder/metadata.json.
// Creates the folder. Throws IoError when it cannot be written, ConfigError when the
// metadata does not fit the model (joint count, layout widths).
void save_artifact(const MlpRegressor& model, ArtifactMetadata metadata,
                   const std::filesystem::path& folder);

// NonFiniteInput: a NaN or Inf in x (a dropped encoder); InternalError: libtorch failed.
enum class InferStatus { Ok = 0, NonFiniteInput, InternalError };

// What the caller requires of a loaded artifact.
struct ArtifactExpectation {
  std::vector<std::string> joint_order;
  std::size_t history_length_k = 0;
};

class MappingModel {
 public:
  // Throws IoError (missing file), FormatError (corrupt model.pt / metadata.json) or
  // ConfigError (joint order or K differ from `expected`); each names the file.
  static MappingModel load(const std::filesystem::path& folder,
                           const ArtifactExpectation& expected);
  MappingModel(MappingModel&&) noexcept;
  MappingModel& operator=(MappingModel&&) noexcept;
  ~MappingModel();

  // Real-time path: x has input_size() floats, y receives output_size() floats. Preallocated
  // tensors, no heap allocation of ours per call, never throws. y is untouched unless Ok.
  InferStatus infer(const float* x, float* y) noexcept;

  // Batch path through the TorchScript module itself (the same graph Python runs).
  Matrix predict(const Matrix& x) const;

  std::size_t input_size() const;
  std::size_t output_size() const;
  const ArtifactMetadata& metadata() const;

 private:
  struct Impl;
  explicit MappingModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi::learn
