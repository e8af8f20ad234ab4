#pragma once
// What a policy trained on an exported dataset must be fed: the sample
// options the export wrote into the dataset's manifest.json (`options`: fps,
// image size, wrist rotation / frame / inclusion, action timing, the image
// projection and its lens), with the dataset's condition and mapping. A
// rollout reads them from the dataset instead of trusting command-line
// defaults, so the live observation is the training sample (docs/POLICY.md).
#include <filesystem>
#include <string>

#include "core/export/sample_contract.hpp"

namespace seedumi {

struct DatasetContract {
  SampleOptions sample;
  std::string condition;    // "T", "P-", "P+"
  std::string mapping_uid;  // empty for T
  std::string format;       // "lerobot", "act", ...
};

// ConfigError naming the dataset and the field: no manifest.json, not JSON, a
// field missing or of an unknown value.
DatasetContract read_dataset_contract(const std::filesystem::path& dataset);

}  // namespace seedumi
