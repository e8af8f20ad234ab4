#include "app/studio/live_adapters.hpp"

#include <QString>

#include "app/studio/studio_rig.hpp"
#include "core/hand/hand_layout.hpp"

namespace seedumi::studio {

std::int64_t HubTraceSource::now_ns() const {
  return monotonic_now_ns();
}

TraceSamples HubTraceSource::samples_since(TraceSide side, std::int64_t since_ns) const {
  const StreamKind kind =
      side == TraceSide::Human ? StreamKind::HumanEncoders : StreamKind::RobotEncoders;
  HistorySnapshot snap = hub_.history(kind).snapshot_since(since_ns);
  TraceSamples out;
  out.width = snap.width;
  out.t_ns = std::move(snap.t_host_ns);
  out.values = std::move(snap.values);
  return out;
}

std::vector<TraceChannel> hand_trace_channels() {
  std::vector<TraceChannel> channels;
  for (const JointInfo& j : HandLayout::wuji().joints()) {
    channels.push_back({QString::fromUtf8(j.name.data(), static_cast<qsizetype>(j.name.size())),
                        j.limits.lower_rad, j.limits.upper_rad});
  }
  return channels;
}

HealthRowLevel row_level(HealthLevel level) {
  switch (level) {
    case HealthLevel::Ok:
      return HealthRowLevel::Ok;
    case HealthLevel::Warning:
      return HealthRowLevel::Warning;
    case HealthLevel::Error:
      return HealthRowLevel::Error;
  }
  return HealthRowLevel::Error;
}

HealthSnapshot health_snapshot(const HealthReport& report) {
  HealthSnapshot out;
  out.recording = report.recording;
  out.recorder_error = QString::fromStdString(report.recorder_error);
  for (const StreamHealth& s : report.streams) {
    HealthRow row;
    row.name = QString::fromStdString(s.name);
    row.rate_hz = s.rate_hz;
    row.nominal_rate_hz = s.nominal_rate_hz;
    row.received = s.received;
    row.written = s.written;
    row.dropped = s.dropped;
    row.drop_fraction = s.drop_fraction();
    row.queue_depth = s.queue_depth;
    row.queue_capacity = s.queue_capacity;
    row.last_sample_age_ns = s.last_sample_age_ns;
    row.level = row_level(s.level());
    out.rows.push_back(row);
  }
  return out;
}

FisheyeFeed::Update FisheyeFeed::poll(const StreamHub& hub, const HealthReport& report) {
  Update u;
  for (const StreamHealth& s : report.streams) {
    if (s.kind != StreamKind::Fisheye) continue;
    u.stats.measured_fps = s.rate_hz;
    u.stats.nominal_fps = s.nominal_rate_hz;
    u.stats.frame_age_ns = s.last_sample_age_ns;
    // While recording, frames the recorder could not queue are the drops that cost data.
    u.stats.frames_dropped = report.recording ? s.dropped : 0;
  }
  const LatestFrame latest = hub.latest_frame();
  u.stats.frames_received = latest.frames_received;
  if (latest.frame.bgr && latest.frames_received > 0) {
    // Frames the camera numbered but the hub never saw were lost before the studio.
    const std::uint64_t produced = latest.frame.frame_index + 1;
    if (produced > latest.frames_received)
      u.stats.frames_dropped += produced - latest.frames_received;
  }
  if (latest.frames_received != shown_frames_received_ && latest.frame.bgr) {
    u.image =
        FisheyeView::imageFromBgr24(latest.frame.bgr, latest.frame.width, latest.frame.height);
    u.new_frame = !u.image.isNull();
    shown_frames_received_ = latest.frames_received;
  }
  return u;
}

namespace {

TeleopLatencyFigure figure(const LatencySummary& l) {
  return {l.count, l.p50_ms, l.p99_ms};
}

}  // namespace

std::optional<TeleopHealth> teleop_health(StudioRig& rig) {
  TeleopLoop* loop = rig.teleop();
  if (loop == nullptr) return std::nullopt;
  const TeleopStats s = loop->stats();
  TeleopHealth h;
  h.state = QString::fromStdString(std::string(teleop_state_name(s.state)));
  h.mapping = QString::fromStdString(s.mapping_uid + " (" +
                                     std::string(teleop_mapping_name(s.mapping)) + ")");
  h.level = s.state == TeleopState::Running           ? HealthRowLevel::Ok
            : s.state == TeleopState::HumanStreamLost ? HealthRowLevel::Warning
                                                      : HealthRowLevel::Error;
  h.sample_to_command = figure(s.sample_to_command);
  h.command_to_response = figure(s.command_to_response);
  h.studio_added = figure(s.studio_added);
  h.stream_losses = s.stream_losses;
  h.resumes = s.resumes;
  const GuardCounters& c = s.guard.counters;
  h.guard_clamped = c.clamped;
  h.guard_step_limited = c.step_limited;
  h.guard_holds = c.holds;
  h.guard_faults = c.faults;
  h.guard_estops = c.estops;
  h.guard_text = QString::fromStdString(format_guard_status(s.guard));
  if (!s.stop_reason.empty())
    h.state += QStringLiteral(": ") + QString::fromStdString(s.stop_reason);
  return h;
}

}  // namespace seedumi::studio
