#pragma once
// What the Export dialog drives: the dataset export pipeline (app/pipelines/export) behind a
// narrow interface of plain core types. The studio's implementation
// (app/studio/studio_export_backend.hpp) plans on the GUI thread and writes on a worker
// thread; tests use a fake paced by step().
//
// Thread rule: every call and every callback on the GUI thread. start() returns at once;
// progress and finished follow later, never from inside the call.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/catalog/catalog_types.hpp"
#include "core/export/act_hdf5_writer.hpp"
#include "core/export/sample_contract.hpp"

namespace seedumi {

struct ExportRequest {
  ExportFormat format = ExportFormat::LeRobot;
  ExportCondition condition = ExportCondition::PPlus;
  std::string mapping_uid;        // P- / P+
  std::vector<std::string> uids;  // empty: every episode of the condition's kind
  SampleOptions sample;
  ActImageStorage act_images = ActImageStorage::Raw;  // ACT only: Jpeg for act-plus-plus
  std::filesystem::path out;
};

// A mapping the dialog may offer: only ones that passed validation, with their figures.
struct ExportMappingChoice {
  std::string uid;
  std::string kind;     // "p_minus", "p_plus"
  std::string summary;  // e.g. "P+ free 0.0101 rad, contact 0.0103 rad"
};

struct ExportSummary {
  std::size_t episodes = 0;
  std::size_t frames = 0;
  double duration_s = 0.0;
  std::uint64_t estimated_bytes = 0;
  std::vector<std::string> skipped;  // "uid: reason"
};

struct ExportRunProgress {
  std::size_t episodes_done = 0;
  std::size_t episodes_total = 0;
  std::size_t frames_done = 0;
  std::size_t frames_total = 0;
  double eta_s = 0.0;
};

enum class ExportOutcome : std::uint8_t { Written = 1, Cancelled, Failed };

struct ExportResult {
  ExportOutcome outcome = ExportOutcome::Failed;
  std::string error;  // Failed: why
  std::filesystem::path path;
  std::size_t episodes = 0;
  std::size_t frames = 0;
  std::uint64_t bytes = 0;
  std::vector<std::string> skipped;
};

class ExportBackend {
 public:
  using ProgressFn = std::function<void(const ExportRunProgress&)>;
  using FinishedFn = std::function<void(const ExportResult&)>;

  virtual ~ExportBackend() = default;
  // Mappings of the condition's kind that passed validation, newest first; empty for T.
  virtual std::vector<ExportMappingChoice> mappings(ExportCondition condition) const = 0;
  // What the request would write. Throws seedumi::Error naming what is wrong (no episodes, a
  // missing stream, a mapping of the wrong kind).
  virtual ExportSummary summarize(const ExportRequest& request) = 0;
  // False when one is running already.
  virtual bool start(const ExportRequest& request, ProgressFn progress, FinishedFn finished) = 0;
  virtual void cancel() = 0;
  virtual bool busy() const = 0;
};

}  // namespace seedumi
