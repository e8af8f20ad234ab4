#include "app/cli/json_views.hpp"

namespace seedumi::cli {
namespace {
template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json to_json(const EpisodeRecord& r) {
  return {{"uid", r.uid},
          {"session_uid", r.session_uid},
          {"kind", std::string(episode_kind_name(r.kind))},
          {"task", r.task},
          {"object", r.object},
          {"operator", r.operator_name},
          {"started_utc", format_utc(r.started_ns)},
          {"started_ns", r.started_ns},
          {"ended_ns", optional_json(r.ended_ns)},
          {"duration_s", r.ended_ns ? double(*r.ended_ns - r.started_ns) * 1e-9 : 0.0},
          {"status", std::string(episode_status_name(r.status))},
          {"success", optional_json(r.success)},
          {"trim_in_ns", optional_json(r.trim_in_ns)},
          {"trim_out_ns", optional_json(r.trim_out_ns)},
          {"notes", r.notes},
          {"path", r.relative_path},
          {"mapping_uid", r.mapping_uid}};
}

nlohmann::json to_json(const EpisodeSummary& s) {
  nlohmann::json streams = nlohmann::json::array();
  for (const auto& c : s.streams) {
    streams.push_back({{"stream", c.stream},
                       {"received", c.received},
                       {"written", c.written},
                       {"dropped", c.dropped}});
  }
  return {{"uid", s.uid},
          {"folder", s.folder.string()},
          {"status", std::string(episode_status_name(s.status))},
          {"duration_s", double(s.duration_ns) * 1e-9},
          {"stop_to_ready_s", double(s.stop_to_ready_ns) * 1e-9},
          {"streams", streams},
          {"error", s.error}};
}

nlohmann::json to_json(const RecoveryOutcome& r) {
  nlohmann::json streams = nlohmann::json::array();
  for (const auto& s : r.streams) {
    streams.push_back({{"stream", s.name}, {"rows", s.rows}, {"last_host_ns", s.last_host_ns}});
  }
  return {{"uid", r.uid},
          {"folder", r.folder.string()},
          {"status", std::string(episode_status_name(r.status))},
          {"streams", streams},
          {"video_frames", r.video_frames},
          {"note", r.note},
          {"error", r.error}};
}

nlohmann::json to_json(const HealthReport& h) {
  nlohmann::json streams = nlohmann::json::array();
  for (const auto& s : h.streams) {
    streams.push_back(
        {{"stream", s.name},
         {"rate_hz", s.rate_hz},
         {"nominal_rate_hz", s.nominal_rate_hz},
         {"received", s.received},
         {"written", s.written},
         {"dropped", s.dropped},
         {"queue_depth", s.queue_depth},
         {"queue_capacity", s.queue_capacity},
         {"last_sample_age_ms", s.last_sample_age_ns < 0
                                    ? nlohmann::json(nullptr)
                                    : nlohmann::json(double(s.last_sample_age_ns) * 1e-6)},
         {"level", std::string(health_level_name(s.level()))}});
  }
  return {{"recording", h.recording}, {"recorder_error", h.recorder_error}, {"streams", streams}};
}

}  // namespace seedumi::cli
