// Dataset export (dataset_export.hpp): select -> plan (every episode opened once, so a missing
// stream is refused by name before anything is written) -> write through one format sink ->
// manifest -> rename into place -> catalog.
#include "app/pipelines/export/dataset_export.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <random>

#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/pipelines/calibration/paired_dataset.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "app/pipelines/export/dataset_append.hpp"
#include "app/pipelines/export/export_sinks.hpp"
#include "app/pipelines/export/mapped_commands.hpp"
#include "core/build_info.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/jobs/prefetcher.hpp"
#include "core/storage/episode_store.hpp"
#include "core/storage/file_util.hpp"
#include "core/storage/sha256.hpp"
#include "core/storage/staged_output.hpp"
#include "core/time/clock.hpp"

namespace seedumi {
namespace {

using export_detail::AppendTarget;
using export_detail::DatasetSink;
using export_detail::EpisodeMeta;
using export_detail::SinkLayout;

constexpr const char* kManifestFileName = "manifest.json";
// An episode without a trim out point runs to its end; the sampler stops where its streams do.
constexpr TimeNs kOpenEndNs = std::numeric_limits<TimeNs>::max() / 4;
// Samples the sampler thread may run ahead of the sink (each about 150 kB at 224x224).
constexpr std::size_t kSamplesAhead = 4;

struct Planned {
  EpisodeRecord record;
  std::filesystem::path folder;
  TimeSpan span;
  std::size_t frames = 0;  // samples the episode gives at the export's fps
};

struct MappingChoice {
  StoredMapping stored;
  std::string sha256;  // of the mapping folder's files
};

EpisodeKind kind_for(ExportCondition c) {
  return c == ExportCondition::T ? EpisodeKind::Teleoperation : EpisodeKind::HumanDemo;
}

std::optional<MappingChoice> check_mapping(const DataRoot& root, const Catalog& catalog,
                                           const DatasetExportOptions& o) {
  if (o.condition == ExportCondition::T) {
    if (!o.mapping_uid.empty())
      throw ConfigError(
          "export: condition T uses the robot commands that were recorded; "
          "drop --mapping " +
          o.mapping_uid);
    return std::nullopt;
  }
  const std::string condition(export_condition_name(o.condition));
  if (o.mapping_uid.empty())
    throw ConfigError("export: condition " + condition +
                      " needs --mapping UID (see `seedumi mapping list`)");
  MappingChoice m{find_stored_mapping(root, catalog, o.mapping_uid), {}};
  const std::string want = o.condition == ExportCondition::PMinus ? "p_minus" : "p_plus";
  if (m.stored.record.kind != want)
    throw ConfigError("export: condition " + condition + " needs a " + want + " mapping; " +
                      o.mapping_uid + " is " + m.stored.record.kind);
  if (m.stored.record.validation != MappingValidation::Passed)
    throw ConfigError("export: mapping " + o.mapping_uid + " failed validation (" +
                      m.stored.record.notes + "); it is never used to build a dataset");
  m.sha256 = sha256_of_folder(m.stored.folder);
  return m;
}

std::vector<EpisodeRecord> select_episodes(const Catalog& catalog, const DatasetExportOptions& o) {
  EpisodeFilter f = o.selection.filter;
  f.kind = kind_for(o.condition);
  f.discarded = DiscardedEpisodes::Exclude;  // the bin never goes into a dataset
  std::vector<EpisodeRecord> out;
  for (EpisodeRecord& r : catalog.list_episodes(f)) {
    if (r.status != EpisodeStatus::Complete && r.status != EpisodeStatus::Recovered) continue;
    if (o.selection.operator_name && r.operator_name != *o.selection.operator_name) continue;
    if (!o.selection.uids.empty() && std::find(o.selection.uids.begin(), o.selection.uids.end(),
                                               r.uid) == o.selection.uids.end())
      continue;
    out.push_back(std::move(r));
  }
  for (const std::string& uid : o.selection.uids) {
    const bool found = std::any_of(out.begin(), out.end(),
                                   [&uid](const EpisodeRecord& r) { return r.uid == uid; });
    if (!found)
      throw ConfigError("export: episode '" + uid + "' is not a finished, kept " +
                        std::string(episode_kind_name(kind_for(o.condition))) +
                        " episode matching the selection");
  }
  if (out.empty())
    throw ConfigError("export: no " + std::string(episode_kind_name(kind_for(o.condition))) +
                      " episodes match the selection (condition " +
                      std::string(export_condition_name(o.condition)) + ")");
  return out;
}

SamplerConfig sampler_config(const DatasetExportOptions& o, const Planned& p,
                             ReplayMapping* mapping) {
  SamplerConfig c;
  c.sample = o.sample;
  c.span = p.span;
  if (o.condition == ExportCondition::T) {
    c.state_source = EncoderSide::Robot;
    c.command_source = CommandSource::RecordedRobotCommands;
  } else {
    c.state_source = EncoderSide::Human;
    c.command_source = CommandSource::External;
    c.external_commands = mapped_commands(p.folder / kEpisodeFile, *mapping, o.mapping_uid);
  }
  return c;
}

TimeSpan span_of(const EpisodeRecord& r) {
  TimeNs duration = kOpenEndNs;
  if (r.ended_ns) duration = std::max<TimeNs>(*r.ended_ns - r.started_ns, 1);
  return effective_span({r.trim_in_ns, r.trim_out_ns}, duration);
}

// Opens every episode once: a missing stream is refused (or skipped) by name before anything is
// written, and the frame counts give the progress its total.
std::vector<Planned> plan(const DataRoot& root, const std::vector<EpisodeRecord>& episodes,
                          const DatasetExportOptions& o, ReplayMapping* mapping,
                          std::vector<SkippedEpisodeReport>& skipped, const CancelToken& cancel) {
  std::vector<Planned> out;
  for (const EpisodeRecord& r : episodes) {
    if (cancel.cancelled()) break;
    Planned p{r, root.path() / r.relative_path, span_of(r), 0};
    try {
      const EpisodeSampler s = EpisodeSampler::open(p.folder, sampler_config(o, p, mapping));
      p.frames = s.sample_count();
    } catch (const FormatError& e) {
      if (o.incomplete == IncompleteEpisodes::Refuse)
        throw ConfigError("export: episode " + r.uid + " cannot be sampled: " + e.what() +
                          " (--skip-incomplete leaves such episodes out)");
      skipped.push_back({r.uid, e.what()});
      continue;
    }
    out.push_back(std::move(p));
  }
  return out;
}

// ACT's equal-length option: the frames each episode contributes.
std::size_t frames_for(const DatasetExportOptions& o, const std::vector<Planned>& all,
                       const Planned& p) {
  if (o.format != ExportFormat::Act || o.act_equal_length == ActEqualLength::Keep) return p.frames;
  std::size_t lo = p.frames, hi = p.frames;
  for (const Planned& q : all) {
    lo = std::min(lo, q.frames);
    hi = std::max(hi, q.frames);
  }
  return o.act_equal_length == ActEqualLength::Crop ? lo : hi;
}

// "fisheye" (the frame as recorded), or the pinhole view and the lens it was undistorted with.
nlohmann::json image_projection_json(const SampleOptions& s) {
  if (s.projection == ImageProjection::Fisheye) return {{"kind", "fisheye"}};
  const FisheyeLens& l = s.lens;
  return {{"kind", "pinhole"},
          {"fov_deg", s.pinhole_fov_deg},
          {"lens",
           {{"model", "kannala_brandt_kb4"},
            {"width", l.width},
            {"height", l.height},
            {"fx", l.fx},
            {"fy", l.fy},
            {"cx", l.cx},
            {"cy", l.cy},
            {"k", l.k},
            {"fov_deg", l.fov_deg}}}};
}

nlohmann::json options_json(const DatasetExportOptions& o) {
  const SampleOptions& s = o.sample;
  return {{"format", export_format_name(o.format)},
          {"condition", export_condition_name(o.condition)},
          {"mapping_uid", o.mapping_uid},
          {"fps", s.fps},
          {"image_size", {s.image_width, s.image_height}},
          {"wrist_rotation", s.wrist_rotation == WristRotation::AxisAngle ? "axis_angle" : "rot6d"},
          {"wrist_frame", s.wrist_frame == WristFrame::Absolute ? "absolute" : "relative_to_first"},
          {"wrist_in_observation", s.wrist_in_observation == WristInObservation::Included},
          {"action_timing", s.action_timing == ActionTiming::SameTick ? "same_tick" : "next_tick"},
          {"skip_incomplete", o.incomplete == IncompleteEpisodes::Skip},
          {"act_equal_length", o.act_equal_length == ActEqualLength::Keep  ? "keep"
                               : o.act_equal_length == ActEqualLength::Pad ? "pad"
                                                                           : "crop"},
          {"act_images", o.act_images == ActImageStorage::Jpeg ? "jpeg" : "raw"},
          {"act_jpeg_quality", o.act_images == ActImageStorage::Jpeg
                                   ? nlohmann::json(o.act_jpeg_quality)
                                   : nlohmann::json(nullptr)},
          {"valid_fraction", o.valid_fraction},
          {"seed", o.seed},
          {"image_projection", image_projection_json(s)}};
}

// The manifest fields that say how every sample was made (what an append must match).
nlohmann::json manifest_header(const DatasetExportOptions& o,
                               const std::optional<MappingChoice>& mapping) {
  nlohmann::json h = {
      {"format", export_format_name(o.format)},
      {"condition", export_condition_name(o.condition)},
      {"mapping", mapping ? nlohmann::json{{"uid", o.mapping_uid},
                                           {"kind", mapping->stored.record.kind},
                                           {"folder", mapping->stored.folder.string()},
                                           {"sha256", mapping->sha256}}
                          : nlohmann::json(nullptr)},
      {"options", options_json(o)},
      {"state_names", state_names(o.sample)},
      {"action_names", action_names(o.sample)}};
  // Lets a later append tell this layout from the one before the list<string> tasks column.
  if (o.format == ExportFormat::LeRobot) h["layout"] = {{"lerobot_episodes_tasks", "list<string>"}};
  return h;
}

std::uint64_t folder_bytes(const std::filesystem::path& folder) {
  std::uint64_t total = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder, ec))
    if (e.is_regular_file(ec)) total += e.file_size(ec);
  return total;
}

// Writes one episode's samples (cropped or padded to `frames`); false when cancelled. The
// sampler (decode, resize, mapping) runs a few frames ahead on its own thread while the sink
// writes: the two halves take about the same time, so an export uses both cores.
bool write_episode(DatasetSink& sink, const Planned& p, const SamplerConfig& config,
                   std::size_t frames, const CancelToken& cancel,
                   const std::function<void(std::size_t)>& on_frame) {
  EpisodeSampler sampler = EpisodeSampler::open(p.folder, config);
  sink.begin_episode({p.record.uid, p.record.task, p.record.success});
  Prefetcher<EpisodeSample> ahead(kSamplesAhead,
                                  [&sampler](EpisodeSample& s) { return sampler.next(s); });
  EpisodeSample sample;
  std::size_t written = 0;
  while (written < frames) {
    if (cancel.cancelled()) return false;
    EpisodeSample* next = ahead.next();
    if (next == nullptr) break;
    std::swap(sample, *next);  // the slot gets this sample's buffers back: no copy, no allocation
    sink.append(sample);
    on_frame(++written);
  }
  // Pad: the last frame held, with frame_index and timestamp running on.
  while (written < frames) {
    if (cancel.cancelled()) return false;
    ++sample.frame_index;
    sample.timestamp_s = static_cast<double>(sample.frame_index) / config.sample.fps;
    sink.append(sample);
    on_frame(++written);
  }
  sink.end_episode();
  return true;
}

// Bytes per frame as stored: raw RGB in HDF5, zstd-compressed RGB in zarr (about a third of a
// rendered frame), H.264 in LeRobot (about a fiftieth at crf 26); plus the float vectors.
std::uint64_t bytes_per_frame(const DatasetExportOptions& o) {
  const double image = 3.0 * o.sample.image_width * o.sample.image_height;
  const double vectors = 4.0 * static_cast<double>(state_width(o.sample) + action_width(o.sample));
  double stored = image;
  if (o.format == ExportFormat::Zarr) stored = image / 3.0;
  // JPEG rows are padded to the longest frame's; a fisheye frame at quality 50 is about a tenth.
  if (o.format == ExportFormat::Act && o.act_images == ActImageStorage::Jpeg) stored = image / 8.0;
  if (o.format == ExportFormat::LeRobot) stored = image / 50.0;
  if (o.format == ExportFormat::Robomimic) stored = 2.0 * image;  // obs and next_obs
  return static_cast<std::uint64_t>(stored + vectors);
}

}  // namespace

namespace {

// What both the summary and the export start from: the checked mapping (loaded once) and every
// selected episode opened once.
struct Prepared {
  std::optional<MappingChoice> choice;
  std::optional<ReplayMapping> mapping;
  std::vector<Planned> planned;
  std::vector<SkippedEpisodeReport> skipped;
  std::optional<AppendTarget> target;  // appending: the dataset's manifest, checked
  ReplayMapping* mapping_ptr() { return mapping ? &*mapping : nullptr; }
};

// Appending: episodes the dataset holds already are skipped by name; none left is an error.
std::vector<EpisodeRecord> not_in_dataset(std::vector<EpisodeRecord> selected,
                                          const AppendTarget& target, const std::string& out,
                                          std::vector<SkippedEpisodeReport>& skipped) {
  std::vector<EpisodeRecord> kept;
  std::string held;
  for (EpisodeRecord& r : selected) {
    const auto found = target.episodes.find(r.uid);
    if (found == target.episodes.end()) {
      kept.push_back(std::move(r));
      continue;
    }
    skipped.push_back(
        {r.uid, "already in the dataset as episode " + std::to_string(found->second)});
    held += (held.empty() ? "" : ", ") + r.uid;
  }
  if (kept.empty())
    throw ConfigError("export --append: every selected episode is in " + out + " already (" + held +
                      "); nothing to append");
  return kept;
}

Prepared prepare(const DataRoot& root, const Catalog& catalog, const DatasetExportOptions& o,
                 const CancelToken& cancel) {
  validate(o.sample);
  Prepared p;
  p.choice = check_mapping(root, catalog, o);
  if (p.choice)
    p.mapping.emplace(ReplayMapping::load({ReplayMappingKind::Learned, p.choice->stored.folder},
                                          stored_history_length(p.choice->stored.folder),
                                          o.mapping_uid));
  std::vector<EpisodeRecord> selected = select_episodes(catalog, o);
  if (o.destination == ExportDestination::AppendToExisting) {
    p.target = export_detail::open_append_target(o.out, manifest_header(o, p.choice));
    selected = not_in_dataset(std::move(selected), *p.target, o.out.string(), p.skipped);
  }
  p.planned = plan(root, selected, o, p.mapping_ptr(), p.skipped, cancel);
  return p;
}

}  // namespace

ExportPlanReport plan_export(const DataRoot& root, const Catalog& catalog,
                             const DatasetExportOptions& o, const CancelToken& cancel) {
  Prepared prepared = prepare(root, catalog, o, cancel);
  const std::vector<Planned>& planned = prepared.planned;
  ExportPlanReport out;
  out.skipped = std::move(prepared.skipped);
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const std::size_t frames = frames_for(o, planned, planned[i]);
    out.episodes.push_back({planned[i].record.uid, i, frames});
    out.frames += frames;
  }
  out.duration_s = static_cast<double>(out.frames) / o.sample.fps;
  out.estimated_bytes = out.frames * bytes_per_frame(o);
  return out;
}

DatasetExportReport export_dataset(const DataRoot& root, Catalog& catalog,
                                   const DatasetExportOptions& o, const ExportProgressFn& progress,
                                   const CancelToken& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out.empty()) throw ConfigError("export: --out DIR is required");
  if (!(o.valid_fraction >= 0.0 && o.valid_fraction < 1.0))
    throw ConfigError("export: --valid-fraction must be in [0, 1)");
  if (o.act_images == ActImageStorage::Jpeg && o.format != ExportFormat::Act)
    throw ConfigError("export: JPEG images (--act-images jpeg) are an ACT option, not " +
                      std::string(export_format_name(o.format)));
  if (o.act_images == ActImageStorage::Jpeg &&
      !(o.act_jpeg_quality >= 1 && o.act_jpeg_quality <= 100))
    throw ConfigError("export: --act-jpeg-quality " + std::to_string(o.act_jpeg_quality) +
                      " is not in [1, 100]");
  Prepared prepared = prepare(root, catalog, o, cancel);
  const std::vector<Planned>& planned = prepared.planned;
  const std::optional<MappingChoice>& mapping_choice = prepared.choice;

  DatasetExportReport report;
  report.path = std::filesystem::absolute(o.out);
  report.skipped = std::move(prepared.skipped);
  if (cancel.cancelled()) {
    report.status = ExportStatus::Cancelled;
    return report;
  }
  if (planned.empty())
    throw ConfigError("export: every selected episode was skipped as incomplete");

  const bool append = o.destination == ExportDestination::AppendToExisting;
  report.destination = o.destination;
  // New: ConfigError when the destination exists. Append: a linked copy of the dataset.
  StagedOutput staged(report.path, append ? StagingStart::CopyOfExisting : StagingStart::Empty);
  const std::size_t first_index = append ? prepared.target->episode_count : 0;
  const std::uint64_t bytes_before = append ? folder_bytes(report.path) : 0;
  DatasetExportRecord row;
  row.uid = make_export_uid(realtime_now_ns(), std::random_device{}());
  row.format = o.format;
  row.condition = o.condition;
  row.mapping_uid = o.mapping_uid;
  row.path = report.path.string();
  row.options_json = options_json(o).dump();
  catalog.begin_export(row);
  report.export_uid = row.uid;

  SinkLayout layout;
  layout.sample = o.sample;
  layout.state_names = state_names(o.sample);
  layout.action_names = action_names(o.sample);
  layout.valid_fraction = o.valid_fraction;
  layout.seed = o.seed;
  layout.act_jpeg_quality = o.act_images == ActImageStorage::Jpeg ? o.act_jpeg_quality : 0;
  if (append) {
    layout.mode = export_detail::SinkMode::Append;
    layout.tasks = prepared.target->tasks;
  }

  ExportProgress pg;
  pg.episodes_total = planned.size();
  for (const Planned& p : planned) pg.frames_total += frames_for(o, planned, p);
  nlohmann::json sources = nlohmann::json::array();
  try {
    std::unique_ptr<DatasetSink> sink =
        export_detail::make_sink(o.format, staged.staging_path(), layout);
    for (std::size_t i = 0; i < planned.size(); ++i) {
      const Planned& p = planned[i];
      const std::size_t frames = frames_for(o, planned, p);
      pg.episode_uid = p.record.uid;
      const std::size_t before = pg.frames_done;
      const bool whole = write_episode(
          *sink, p, sampler_config(o, p, prepared.mapping_ptr()), frames, cancel,
          [&](std::size_t done) {
            pg.frames_done = before + done;
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            pg.eta_s = pg.frames_done > 0
                           ? elapsed / static_cast<double>(pg.frames_done) *
                                 static_cast<double>(pg.frames_total - pg.frames_done)
                           : 0.0;
            if (progress && (done % 30 == 0 || done == frames)) progress(pg);
          });
      if (!whole) {
        catalog.finish_export(row.uid, ExportStatus::Cancelled, 0, 0, 0, {}, realtime_now_ns());
        report.status = ExportStatus::Cancelled;
        return report;  // the staging folder goes with `staged`
      }
      const std::size_t index = first_index + i;
      catalog.add_exported_episode(row.uid, p.record.uid, static_cast<std::int64_t>(index),
                                   static_cast<std::int64_t>(frames));
      report.episodes.push_back({p.record.uid, index, frames});
      sources.push_back({{"uid", p.record.uid},
                         {"dataset_index", index},
                         {"source_path", p.folder.string()},
                         {"task", p.record.task},
                         {"object", p.record.object},
                         {"operator", p.record.operator_name},
                         {"success", p.record.success ? nlohmann::json(*p.record.success)
                                                      : nlohmann::json(nullptr)},
                         {"span_ns", {p.span.begin_ns, p.span.end_ns}},
                         {"frames", frames}});
      report.frames += frames;
      ++pg.episodes_done;
      if (progress) progress(pg);
    }
    sink->close();
    sink.reset();

    nlohmann::json skipped = nlohmann::json::array();
    for (const auto& sk : report.skipped)
      skipped.push_back({{"uid", sk.uid}, {"reason", sk.reason}});
    if (append) {
      std::vector<std::string> uids;
      for (const auto& e : report.episodes) uids.push_back(e.uid);
      report.manifest =
          export_detail::appended_manifest(*prepared.target, sources,
                                           {{"export_uid", row.uid},
                                            {"appended_utc", format_utc(realtime_now_ns())},
                                            {"studio_version", studio_version()},
                                            {"git_revision", git_revision()},
                                            {"options", options_json(o)},
                                            {"episodes", uids},
                                            {"skipped", skipped}});
    } else {
      report.manifest = manifest_header(o, mapping_choice);
      report.manifest["export_uid"] = row.uid;
      report.manifest["state_source"] =
          o.condition == ExportCondition::T ? "robot_encoders" : "human_encoders";
      report.manifest["hand_command_source"] =
          o.condition == ExportCondition::T ? "robot_commands" : "mapping over human_encoders";
      report.manifest["episodes"] = sources;
      report.manifest["skipped"] = skipped;
      report.manifest["studio_version"] = studio_version();
      report.manifest["git_revision"] = git_revision();
      report.manifest["created_utc"] = format_utc(realtime_now_ns());
    }
    // A new file renamed over the name: an appended dataset's old manifest is never written into.
    write_file_atomically(staged.staging_path() / kManifestFileName,
                          report.manifest.dump(2) + "\n");
    const std::uint64_t bytes_after = folder_bytes(staged.staging_path());
    report.bytes = bytes_after > bytes_before ? bytes_after - bytes_before : 0;
    report.dataset_episodes = first_index + report.episodes.size();
    const std::string manifest_sha = sha256_of_file(staged.staging_path() / kManifestFileName);
    // Two appends at once would each swap in their own copy and lose the other's episodes.
    if (append &&
        sha256_of_file(report.path / kManifestFileName) != prepared.target->manifest_sha256)
      throw IoError("export --append: " + report.path.string() +
                    " changed while this append ran (another append?); it is left as the other "
                    "writer made it and this append's episodes are not in it");
    staged.commit();
    catalog.finish_export(row.uid, ExportStatus::Complete,
                          static_cast<std::int64_t>(report.episodes.size()),
                          static_cast<std::int64_t>(report.frames),
                          static_cast<std::int64_t>(report.bytes), manifest_sha, realtime_now_ns());
    report.status = ExportStatus::Complete;
  } catch (...) {
    try {
      catalog.finish_export(row.uid, ExportStatus::Failed, 0, 0, 0, {}, realtime_now_ns());
    } catch (...) {
    }
    throw;
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

nlohmann::json to_json(const DatasetExportReport& r) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& e : r.episodes)
    episodes.push_back({{"uid", e.uid}, {"dataset_index", e.dataset_index}, {"frames", e.frames}});
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : r.skipped) skipped.push_back({{"uid", s.uid}, {"reason", s.reason}});
  return {{"export_uid", r.export_uid},
          {"path", r.path.string()},
          {"destination", r.destination == ExportDestination::AppendToExisting ? "append" : "new"},
          {"dataset_episodes", r.dataset_episodes},
          {"status", export_status_name(r.status)},
          {"episodes", episodes},
          {"skipped", skipped},
          {"frames", r.frames},
          {"bytes", r.bytes},
          {"wall_s", r.wall_s}};
}

}  // namespace seedumi
