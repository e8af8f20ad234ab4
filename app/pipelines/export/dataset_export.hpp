#pragma once
// Dataset export (paper M.3): catalog episodes -> a dataset that ACT, Diffusion Policy or
// pi0.5 trainers load unmodified (docs/EXPORT.md). One sample contract for every format
// (core/export/sample_contract.hpp, the one the live policy client uses), read from each
// episode by core/export/episode_samples.hpp at the export's fps:
//   condition T   robot-side encoders and the robot commands that were recorded
//                 (teleoperation episodes)
//   P- / P+       human-side encoders; hand commands from the chosen mapping (catalog kind
//                 p_minus / p_plus, validation passed) run over the human encoders and their
//                 history with the same feature code it was trained with (ReplayMapping)
// The dataset is written into a staging folder beside the destination and renamed when whole,
// so a crash, Ctrl-C or a full disk never leaves a half dataset under the final name; the catalog
// records the export (dataset_exports) and which episode went where; manifest.json in the
// dataset names every source, the mapping and a hash of its files, the condition, the options,
// and the studio's version and git revision.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/export/act_hdf5_writer.hpp"
#include "core/export/sample_contract.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"

namespace seedumi {

// Which catalog episodes go in. Discarded episodes never; trims always.
struct ExportSelection {
  EpisodeFilter filter;  // kind is set by the condition
  std::optional<std::string> operator_name;
  std::vector<std::string> uids;  // non-empty: only these (each must match the rest)
};

// Plain ACT stacks every episode to compute its normalisation statistics and needs equal
// lengths; act-plus-plus reads any length.
enum class ActEqualLength : std::uint8_t { Keep = 1, Pad, Crop };
// An episode that lacks a stream the samples need.
enum class IncompleteEpisodes : std::uint8_t { Refuse = 1, Skip };
// NewDataset: options.out must not exist. AppendToExisting (lerobot and zarr): options.out is a
// dataset the studio exported with the same format, condition, mapping (and its files' hash), fps,
// image size, wrist representation and frame, action timing and joint order; its episodes stay
// as they are and the new ones follow. Selected episodes it holds already are skipped by name.
enum class ExportDestination : std::uint8_t { NewDataset = 1, AppendToExisting };

struct DatasetExportOptions {
  ExportFormat format = ExportFormat::LeRobot;
  ExportCondition condition = ExportCondition::PPlus;
  std::string mapping_uid;  // required for P- and P+
  ExportSelection selection;
  SampleOptions sample;
  std::filesystem::path out;  // the dataset folder (must not exist, unless appending)
  ExportDestination destination = ExportDestination::NewDataset;
  IncompleteEpisodes incomplete = IncompleteEpisodes::Refuse;
  ActEqualLength act_equal_length = ActEqualLength::Keep;
  // ACT's images: raw RGB (both ACT loaders), or one JPEG per frame with the `compress` attribute
  // and /compress_len, which only act-plus-plus decodes (cv2.imdecode).
  ActImageStorage act_images = ActImageStorage::Raw;
  int act_jpeg_quality = 50;    // cv2's IMWRITE_JPEG_QUALITY; 50 as ALOHA's compress_data.py
  double valid_fraction = 0.1;  // robomimic mask/valid
  std::uint64_t seed = 1;       // the train / valid split
};

struct ExportProgress {
  std::size_t episodes_done = 0;
  std::size_t episodes_total = 0;
  std::size_t frames_done = 0;
  std::size_t frames_total = 0;
  double eta_s = 0.0;
  std::string episode_uid;  // the one being written
};
using ExportProgressFn = std::function<void(const ExportProgress&)>;

struct ExportedEpisodeReport {
  std::string uid;
  std::size_t dataset_index = 0;
  std::size_t frames = 0;
};
struct SkippedEpisodeReport {
  std::string uid;
  std::string reason;
};

struct DatasetExportReport {
  std::string export_uid;
  std::filesystem::path path;
  ExportStatus status = ExportStatus::Writing;
  std::vector<ExportedEpisodeReport> episodes;
  std::vector<SkippedEpisodeReport> skipped;
  std::size_t frames = 0;
  std::uint64_t bytes = 0;  // what this export wrote (for an append: what it added)
  double wall_s = 0.0;
  nlohmann::json manifest;
  ExportDestination destination = ExportDestination::NewDataset;
  std::size_t dataset_episodes = 0;  // episodes in the dataset afterwards
};

// What an export would write, without writing: the summary the studio shows before it starts.
struct ExportPlanReport {
  std::vector<ExportedEpisodeReport> episodes;  // in dataset order, with their frame counts
  std::vector<SkippedEpisodeReport> skipped;
  std::size_t frames = 0;
  double duration_s = 0.0;            // frames / fps
  std::uint64_t estimated_bytes = 0;  // from the image size and the format's storage
};
// The same checks as export_dataset (ConfigError for bad options, no matching episodes, an
// incomplete episode without Skip); every selected episode is opened once.
ExportPlanReport plan_export(const DataRoot& root, const Catalog& catalog,
                             const DatasetExportOptions& options, const CancelToken& cancel = {});

// Throws ConfigError before anything is written for bad options (a mapping of the wrong kind,
// one that failed validation, T with a mapping), no matching episodes, or an episode missing a
// stream (named) without IncompleteEpisodes::Skip; when appending, also for a destination made
// differently (every mismatching field named) or holding every selected episode already. A
// cancelled export returns with status Cancelled and leaves nothing under options.out (an
// appended dataset exactly as it was); a failure (full disk, a frame that does not decode) is
// recorded as failed in the catalog, removes the staging folder and rethrows. An append works on
// a linked copy of the dataset swapped in atomically at the end (core/storage/staged_output.hpp).
DatasetExportReport export_dataset(const DataRoot& root, Catalog& catalog,
                                   const DatasetExportOptions& options,
                                   const ExportProgressFn& progress = {},
                                   const CancelToken& cancel = {});

nlohmann::json to_json(const DatasetExportReport& report);

}  // namespace seedumi
