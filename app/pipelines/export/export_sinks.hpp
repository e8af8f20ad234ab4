#pragma once
// One sink per dataset format, all fed the same EpisodeSample stream (internal to the export
// pipeline). A sink writes under the staging folder it is given; close() finishes the format's
// files. Destroying an unclosed sink abandons what it wrote (the staging folder goes with it).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"
#include "core/export/episode_samples.hpp"

namespace seedumi::export_detail {

// Create: a new dataset in an empty staging folder. Append: continue the dataset already in the
// staging folder (a linked copy of the destination; LeRobot and zarr only), replacing files by
// rename, never writing into one.
enum class SinkMode : std::uint8_t { Create = 1, Append };

struct SinkLayout {
  SinkMode mode = SinkMode::Create;
  // Append to LeRobot: the dataset's tasks in task_index order (new ones are added after).
  std::vector<std::string> tasks;
  SampleOptions sample;
  std::vector<std::string> state_names;
  std::vector<std::string> action_names;
  std::string robot_type = "seedumi_wuji_hand";
  double valid_fraction = 0.1;
  std::uint64_t seed = 1;
  // ACT only: 0 stores raw RGB; 1..100, one JPEG per frame at that quality (act-plus-plus).
  int act_jpeg_quality = 0;
};

struct EpisodeMeta {
  std::string uid;
  std::string task;  // the catalog task (LeRobot's task string, the prompt)
  std::optional<bool> success;
};

class DatasetSink {
 public:
  virtual ~DatasetSink() = default;
  virtual void begin_episode(const EpisodeMeta& episode) = 0;
  virtual void append(const EpisodeSample& sample) = 0;
  virtual void end_episode() = 0;
  virtual void close() = 0;
};

// `root`: the dataset folder inside the staging area (created by the sink).
std::unique_ptr<DatasetSink> make_sink(ExportFormat format, const std::filesystem::path& root,
                                       const SinkLayout& layout);

}  // namespace seedumi::export_detail
