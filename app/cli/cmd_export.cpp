// seedumi export --format lerobot|act|robomimic|zarr --condition T|P-|P+ [--mapping UID]
//                [--task T] [--object O] [--session S] [--operator NAME] [--success yes|no|any]
//                [--since ISO] [--until ISO] [--episodes UID...] [--fps F] [--image-size WxH]
//                [--wrist-rotation axis-angle|rot6d] [--wrist-frame relative|absolute]
//                [--wrist-in-state] [--skip-incomplete] [--act-equal-length keep|pad|crop]
//                [--act-images raw|jpeg [--act-jpeg-quality Q]] [--valid-fraction X]
//                [--undistort [--rig RIG] [--undistort-fov-deg D]]
//                --out DIR [--append] [--json]
// seedumi exports [--json]
#include "app/cli/cmd_export.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/cli/cancel_watch.hpp"
#include "app/pipelines/export/dataset_export.hpp"
#include "core/errors.hpp"
#include "drivers/registry/all_drivers.hpp"

namespace seedumi::cli {
namespace {

constexpr int kExitCancelled = 130;

struct ExportFlags {
  std::string format = "lerobot";
  std::string condition;
  std::string mapping;
  std::string task, object, session, operator_name, success = "any";
  std::vector<std::string> episodes;
  double fps = 30.0;
  std::string image_size = "224x224";
  std::string wrist_rotation = "axis-angle";
  std::string wrist_frame = "relative";
  bool wrist_in_state = false;
  bool skip_incomplete = false;
  std::string act_equal_length = "keep";
  std::string act_images = "raw";
  int act_jpeg_quality = 50;
  double valid_fraction = 0.1;
  std::uint64_t seed = 1;
  bool undistort = false;
  std::string rig = "sim";  // whose camera lens undistorts
  double undistort_fov_deg = 120.0;
  std::string out;
  bool append = false;
  bool json = false;
};

template <typename Enum, typename NameOf>
Enum parse_named(const std::string& flag, const std::string& value, NameOf from_name,
                 const char* expected) {
  if (const auto e = from_name(value)) return *e;
  throw ConfigError(flag + " '" + value + "': expected " + expected);
}

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X'))
    throw ConfigError("--image-size '" + text + "': expected WIDTHxHEIGHT, e.g. 224x224");
  return {w, h};
}

DatasetExportOptions options_from(const ExportFlags& f) {
  DatasetExportOptions o;
  o.format = parse_named<ExportFormat>("--format", f.format, export_format_from_name,
                                       "lerobot, act, robomimic or zarr");
  if (f.condition.empty()) throw ConfigError("--condition is required: T, P- or P+");
  o.condition = parse_named<ExportCondition>("--condition", f.condition, export_condition_from_name,
                                             "T, P- or P+");
  o.mapping_uid = f.mapping;
  if (!f.task.empty()) o.selection.filter.task = f.task;
  if (!f.object.empty()) o.selection.filter.object = f.object;
  if (!f.session.empty()) o.selection.filter.session_uid = f.session;
  if (!f.operator_name.empty()) o.selection.operator_name = f.operator_name;
  if (f.success == "yes") {
    o.selection.filter.success = SuccessFilter::Success;
  } else if (f.success == "no") {
    o.selection.filter.success = SuccessFilter::Failure;
  } else if (f.success != "any") {
    throw ConfigError("--success '" + f.success + "': expected yes, no or any");
  }
  o.selection.uids = f.episodes;
  o.sample.fps = f.fps;
  std::tie(o.sample.image_width, o.sample.image_height) = parse_size(f.image_size);
  if (f.wrist_rotation == "axis-angle") {
    o.sample.wrist_rotation = WristRotation::AxisAngle;
  } else if (f.wrist_rotation == "rot6d") {
    o.sample.wrist_rotation = WristRotation::Rot6d;
  } else {
    throw ConfigError("--wrist-rotation '" + f.wrist_rotation + "': expected axis-angle or rot6d");
  }
  if (f.wrist_frame == "relative") {
    o.sample.wrist_frame = WristFrame::RelativeToFirst;
  } else if (f.wrist_frame == "absolute") {
    o.sample.wrist_frame = WristFrame::Absolute;
  } else {
    throw ConfigError("--wrist-frame '" + f.wrist_frame + "': expected relative or absolute");
  }
  o.sample.wrist_in_observation =
      f.wrist_in_state ? WristInObservation::Included : WristInObservation::Excluded;
  o.incomplete = f.skip_incomplete ? IncompleteEpisodes::Skip : IncompleteEpisodes::Refuse;
  if (f.act_equal_length == "keep") {
    o.act_equal_length = ActEqualLength::Keep;
  } else if (f.act_equal_length == "pad") {
    o.act_equal_length = ActEqualLength::Pad;
  } else if (f.act_equal_length == "crop") {
    o.act_equal_length = ActEqualLength::Crop;
  } else {
    throw ConfigError("--act-equal-length '" + f.act_equal_length +
                      "': expected keep, pad or crop");
  }
  if (f.act_images == "raw") {
    o.act_images = ActImageStorage::Raw;
  } else if (f.act_images == "jpeg") {
    o.act_images = ActImageStorage::Jpeg;
  } else {
    throw ConfigError("--act-images '" + f.act_images + "': expected raw or jpeg");
  }
  o.act_jpeg_quality = f.act_jpeg_quality;
  o.valid_fraction = f.valid_fraction;
  o.seed = f.seed;
  if (f.undistort) {
    const RigConfig rig = rig_config_for(f.rig);
    const CameraIntrinsics k = camera_intrinsics_of(rig);
    o.sample.projection = ImageProjection::Pinhole;
    o.sample.lens = {k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.k, k.fov_deg};
    o.sample.pinhole_fov_deg = f.undistort_fov_deg;
    try {
      validate(o.sample);  // a bad lens or fov is refused before anything is opened
    } catch (const ConfigError& e) {
      throw ConfigError("--undistort with rig '" + rig.name + "' (" + rig.source.string() +
                        "): " + e.what());
    }
  }
  if (f.out.empty()) throw ConfigError("--out DIR is required");
  o.out = f.out;
  o.destination = f.append ? ExportDestination::AppendToExisting : ExportDestination::NewDataset;
  return o;
}

int run_export(const GlobalOptions& g, const ExportFlags& f) {
  const DatasetExportOptions options = options_from(f);  // bad flags: refused before anything
  CliContext ctx(g);
  CancelWatch watch(options.destination == ExportDestination::AppendToExisting
                        ? "export: interrupted, stopping; the dataset is left as it was"
                        : "export: interrupted, stopping; nothing is left under the destination");
  const DatasetExportReport report = export_dataset(
      ctx.root(), ctx.catalog(), options,
      [](const ExportProgress& p) {
        std::cerr << "[export] episode " << p.episodes_done << "/" << p.episodes_total << ", frame "
                  << p.frames_done << "/" << p.frames_total << ", eta " << static_cast<int>(p.eta_s)
                  << " s (" << p.episode_uid << ")\n";
      },
      watch.token());
  const nlohmann::json j = to_json(report);
  if (g.json || f.json) {
    std::cout << j.dump(2) << std::endl;
  } else if (report.status == ExportStatus::Complete) {
    const bool appended = report.destination == ExportDestination::AppendToExisting;
    std::printf("%s %zu episodes, %zu frames (%.1f MB) to %s in %.1f s (%zu episodes there now)\n",
                appended ? "appended" : "exported", report.episodes.size(), report.frames,
                static_cast<double>(report.bytes) / 1e6, report.path.string().c_str(),
                report.wall_s, report.dataset_episodes);
    for (const auto& s : report.skipped)
      std::printf("skipped %s: %s\n", s.uid.c_str(), s.reason.c_str());
  }
  return report.status == ExportStatus::Cancelled ? kExitCancelled : 0;
}

int run_exports(const GlobalOptions& g, bool json) {
  CliContext ctx(g);
  const auto all = ctx.catalog().exports();
  if (g.json || json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : all) {
      nlohmann::json episodes = nlohmann::json::array();
      for (const auto& x : ctx.catalog().exported_episodes(e.uid))
        episodes.push_back({{"uid", x.episode_uid},
                            {"dataset_index", x.dataset_episode_index},
                            {"frames", x.frames}});
      out.push_back({{"uid", e.uid},
                     {"format", export_format_name(e.format)},
                     {"condition", export_condition_name(e.condition)},
                     {"mapping_uid", e.mapping_uid},
                     {"path", e.path},
                     {"status", export_status_name(e.status)},
                     {"episodes", e.episodes},
                     {"frames", e.frames},
                     {"bytes", e.bytes},
                     {"manifest_sha256", e.manifest_sha256},
                     {"episode_list", episodes}});
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  std::printf("%-36s %-9s %-4s %-9s %8s %8s  %s\n", "uid", "format", "cond", "status", "episodes",
              "frames", "path");
  for (const auto& e : all)
    std::printf("%-36s %-9s %-4s %-9s %8lld %8lld  %s\n", e.uid.c_str(),
                std::string(export_format_name(e.format)).c_str(),
                std::string(export_condition_name(e.condition)).c_str(),
                std::string(export_status_name(e.status)).c_str(),
                static_cast<long long>(e.episodes), static_cast<long long>(e.frames),
                e.path.c_str());
  return 0;
}

}  // namespace

void add_export_commands(CLI::App& app, Runner& run) {
  auto f = std::make_shared<ExportFlags>();
  auto* cmd = app.add_subcommand(
      "export", "a training dataset (LeRobot, ACT, robomimic, zarr) from catalog episodes");
  cmd->add_option("--format", f->format, "lerobot (default), act, robomimic or zarr");
  cmd->add_option("--condition", f->condition,
                  "T (teleoperation, recorded commands), P- or P+ (human demos through a mapping)");
  cmd->add_option("--mapping", f->mapping, "the P- / P+ mapping's uid (seedumi mapping list)");
  cmd->add_option("--task", f->task, "only this task");
  cmd->add_option("--object", f->object, "only this object");
  cmd->add_option("--session", f->session, "only this session");
  cmd->add_option("--operator", f->operator_name, "only this operator");
  cmd->add_option("--success", f->success, "yes, no or any (default)");
  cmd->add_option("--episodes", f->episodes, "only these episode uids");
  cmd->add_option("--fps", f->fps, "sample rate (default 30, the camera's)");
  cmd->add_option("--image-size", f->image_size, "WIDTHxHEIGHT (default 224x224)");
  cmd->add_option("--wrist-rotation", f->wrist_rotation, "axis-angle (default) or rot6d");
  cmd->add_option("--wrist-frame", f->wrist_frame,
                  "relative (to the episode's first pose, default) or absolute");
  cmd->add_flag("--wrist-in-state", f->wrist_in_state, "append the wrist pose to the state");
  cmd->add_flag("--skip-incomplete", f->skip_incomplete,
                "leave out episodes missing a stream (listed) instead of refusing");
  cmd->add_option("--act-equal-length", f->act_equal_length,
                  "keep (act-plus-plus), pad or crop (plain ACT stacks equal lengths)");
  cmd->add_option("--act-images", f->act_images,
                  "raw (both ACT loaders, default) or jpeg (act-plus-plus: compress attr and "
                  "compress_len)");
  cmd->add_option("--act-jpeg-quality", f->act_jpeg_quality,
                  "JPEG quality for --act-images jpeg (default 50, as ALOHA's tools)");
  cmd->add_option("--valid-fraction", f->valid_fraction, "robomimic mask/valid share (0.1)");
  cmd->add_option("--seed", f->seed, "the train / valid split's seed");
  cmd->add_flag("--undistort", f->undistort,
                "re-project the fisheye to a pinhole view through the rig camera's lens");
  cmd->add_option("--rig", f->rig, "the rig whose camera lens --undistort uses (default sim)");
  cmd->add_option("--undistort-fov-deg", f->undistort_fov_deg,
                  "the pinhole view's span across its wider side (default 120)");
  cmd->add_option("--out", f->out, "the dataset folder to create (with --append: to extend)")
      ->required();
  cmd->add_flag("--append", f->append,
                "add the episodes to the existing lerobot or zarr dataset at --out, exported "
                "with the same settings; episodes already in it are skipped");
  cmd->add_flag("--json", f->json, "machine-readable output");
  cmd->callback([f, &run] { run = [f](const GlobalOptions& g) { return run_export(g, *f); }; });

  auto json = std::make_shared<bool>(false);
  auto* list = app.add_subcommand("exports", "the datasets exported from this data folder");
  list->add_flag("--json", *json, "machine-readable output, with each export's episodes");
  list->callback(
      [json, &run] { run = [json](const GlobalOptions& g) { return run_exports(g, *json); }; });
}

}  // namespace seedumi::cli
