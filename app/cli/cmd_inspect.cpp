// seedumi inspect EPISODE: streams with sample counts, time spans, rates,
// drops, status and metadata. Verifies the folder's checksums first.
#include <iostream>

#include "app/cli/cli_context.hpp"
#include "app/cli/json_views.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/manifest.hpp"
#include "core/video/video_reader.hpp"

namespace seedumi::cli {
namespace {

nlohmann::json inspect_folder(const std::filesystem::path& folder, Catalog& catalog) {
  const Manifest manifest = read_manifest(folder);
  verify_manifest(folder, manifest);
  const auto reader = EpisodeReader::open(folder / kEpisodeFile);
  const auto& fh = reader.header();
  const auto& h = fh.header;

  nlohmann::json streams = nlohmann::json::array();
  for (const auto& s : reader.streams()) {
    nlohmann::json j{{"stream", s.schema.name},
                     {"samples", s.rows},
                     {"nominal_rate_hz", s.schema.nominal_rate_hz},
                     {"measured_rate_hz", s.measured_rate_hz}};
    if (s.rows > 0) {
      j["first_s"] = double(s.first_t_host_ns - h.start_anchor.monotonic_ns) * 1e-9;
      j["last_s"] = double(s.last_t_host_ns - h.start_anchor.monotonic_ns) * 1e-9;
      j["span_s"] = double(s.last_t_host_ns - s.first_t_host_ns) * 1e-9;
    }
    if (s.counters) {
      j["received"] = s.counters->received;
      j["written"] = s.counters->written;
      j["dropped"] = s.counters->dropped;
    }
    streams.push_back(std::move(j));
  }
  nlohmann::json video = nullptr;
  if (std::filesystem::exists(folder / kVideoFile)) {
    const auto probe = VideoReader::probe(folder / kVideoFile);
    video = {{"file", kVideoFile},
             {"frames", probe.frame_count},
             {"last_pts_s", double(probe.last_pts_us) * 1e-6},
             {"codec", probe.codec},
             {"width", probe.width},
             {"height", probe.height},
             {"finished_cleanly", probe.finished_cleanly}};
  }
  nlohmann::json out{{"uid", h.episode_uid},
                     {"folder", folder.string()},
                     {"file_status", fh.status},
                     {"manifest", "verified"},
                     {"metadata",
                      {{"session_uid", h.session_uid},
                       {"kind", h.kind},
                       {"task", h.task},
                       {"object", h.object},
                       {"operator", h.operator_name},
                       {"rig", h.rig},
                       {"mapping_uid", h.mapping_uid},
                       {"started_utc", format_utc(h.start_anchor.realtime_ns)},
                       {"joint_names", h.joint_names},
                       {"extra", h.extra}}},
                     {"streams", streams},
                     {"video", video}};
  if (fh.footer)
    out["duration_s"] = double(fh.footer->end_monotonic_ns - h.start_anchor.monotonic_ns) * 1e-9;
  if (const auto row = catalog.get_episode(h.episode_uid)) out["catalog"] = to_json(*row);
  return out;
}

void print_text(const nlohmann::json& j) {
  std::cout << j["uid"].get<std::string>() << "  (" << j["file_status"].get<std::string>() << ")  "
            << j["folder"].get<std::string>() << "\n";
  for (const auto& s : j["streams"]) {
    std::printf(
        "  %-18s %8zu samples  %8.1f Hz  dropped %s\n", s["stream"].get<std::string>().c_str(),
        s["samples"].get<std::size_t>(), s["measured_rate_hz"].get<double>(),
        s.contains("dropped") ? std::to_string(s["dropped"].get<std::uint64_t>()).c_str() : "?");
  }
  if (!j["video"].is_null()) {
    std::printf("  video: %lld frames, %s\n", j["video"]["frames"].get<long long>(),
                j["video"]["codec"].get<std::string>().c_str());
  }
}

}  // namespace

void add_inspect_command(CLI::App& app, Runner& run) {
  auto episode = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("inspect", "describe one episode");
  cmd->add_option("episode", *episode, "episode uid or folder")->required();
  cmd->callback([episode, &run] {
    run = [episode](const GlobalOptions& g) {
      CliContext ctx(g);
      const auto j = inspect_folder(ctx.resolve_episode(*episode), ctx.catalog());
      if (g.json) {
        std::cout << j.dump(2) << std::endl;
      } else {
        print_text(j);
      }
      return 0;
    };
  });
}

}  // namespace seedumi::cli
