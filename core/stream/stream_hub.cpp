#include "core/stream/stream_hub.hpp"

#include <stdexcept>

#include "core/samples/stream_schema.hpp"

namespace seedumi {

std::string_view health_level_name(HealthLevel level) {
  switch (level) {
    case HealthLevel::Ok:
      return "ok";
    case HealthLevel::Warning:
      return "warning";
    case HealthLevel::Error:
      return "error";
  }
  return "unknown";
}

HealthLevel StreamHealth::level() const {
  const double f = drop_fraction();
  if (f > kDropErrorFraction) return HealthLevel::Error;
  if (f > kDropWarningFraction) return HealthLevel::Warning;
  return HealthLevel::Ok;
}

StreamHub::StreamHub(std::size_t history_rows) {
  const auto make = [&](StreamKind kind, std::size_t width, std::size_t rows) {
    state(kind).history = std::make_unique<LiveHistory>(width, rows);
  };
  make(StreamKind::HumanEncoders, kJointCount, history_rows);
  make(StreamKind::RobotEncoders, kJointCount, history_rows);
  make(StreamKind::RobotCommands, kJointCount, history_rows);
  make(StreamKind::RobotJointState, 2 * kJointCount, history_rows);
  make(StreamKind::WristPose, 7, history_rows / 4 + 1);
  // Frames and events keep timestamps only (width 1: frame index, event kind).
  make(StreamKind::Fisheye, 1, 1024);
  make(StreamKind::Events, 1, 256);
}

void StreamHub::count(StreamKind kind, TimeNs host_ns) {
  auto& s = state(kind);
  s.received.fetch_add(1, std::memory_order_relaxed);
  s.last_host_ns.store(host_ns, std::memory_order_relaxed);
}

void StreamHub::on_encoders(EncoderSide side, const EncoderSample& sample) {
  const StreamKind kind = stream_of(side);
  state(kind).history->push(sample.t.host_ns, sample.angle_rad.data());
  count(kind, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_encoders(side, sample);
}

void StreamHub::on_command(const JointCommandSample& sample) {
  state(StreamKind::RobotCommands).history->push(sample.t.host_ns, sample.position_rad.data());
  count(StreamKind::RobotCommands, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_command(sample);
}

void StreamHub::on_joint_state(const JointStateSample& sample) {
  std::array<double, 2 * kJointCount> row{};
  std::copy(sample.position_rad.begin(), sample.position_rad.end(), row.begin());
  std::copy(sample.effort_nm.begin(), sample.effort_nm.end(), row.begin() + kJointCount);
  state(StreamKind::RobotJointState).history->push(sample.t.host_ns, row.data());
  count(StreamKind::RobotJointState, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_joint_state(sample);
}

void StreamHub::on_pose(const PoseSample& sample) {
  const std::array<double, 7> row{sample.position_m[0],       sample.position_m[1],
                                  sample.position_m[2],       sample.orientation_wxyz[0],
                                  sample.orientation_wxyz[1], sample.orientation_wxyz[2],
                                  sample.orientation_wxyz[3]};
  state(StreamKind::WristPose).history->push(sample.t.host_ns, row.data());
  count(StreamKind::WristPose, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_pose(sample);
}

void StreamHub::on_frame(const FrameSample& sample) {
  const double index = static_cast<double>(sample.frame_index);
  state(StreamKind::Fisheye).history->push(sample.t.host_ns, &index);
  {
    std::lock_guard lock(frame_mutex_);
    latest_frame_.frame = sample;
    ++latest_frame_.frames_received;
  }
  count(StreamKind::Fisheye, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_frame(sample);
}

void StreamHub::on_event(const EventSample& sample) {
  // Events come from operator threads, several at a time; the history needs one writer.
  {
    std::lock_guard lock(event_mutex_);
    const double kind = static_cast<double>(sample.kind);
    state(StreamKind::Events).history->push(sample.t.host_ns, &kind);
  }
  count(StreamKind::Events, sample.t.host_ns);
  if (auto r = recorder_.load()) r->on_event(sample);
}

void StreamHub::attach_recorder(std::shared_ptr<RecordingSink> recorder) {
  recorder_.store(std::move(recorder));
}

std::shared_ptr<RecordingSink> StreamHub::detach_recorder() {
  return recorder_.exchange(nullptr);
}

const LiveHistory& StreamHub::history(StreamKind kind) const {
  return *state(kind).history;
}

LatestFrame StreamHub::latest_frame() const {
  std::lock_guard lock(frame_mutex_);
  return latest_frame_;
}

std::uint64_t StreamHub::received(StreamKind kind) const {
  return state(kind).received.load(std::memory_order_relaxed);
}

TimeNs StreamHub::last_host_ns(StreamKind kind) const {
  return state(kind).last_host_ns.load(std::memory_order_relaxed);
}

HealthReport HealthMonitor::poll(const StreamHub& hub) {
  HealthReport report;
  report.at_ns = monotonic_now_ns();
  Mark mark{report.at_ns, {}};
  for (std::size_t k = 0; k < kStreamKindCount; ++k) mark.received[k] = hub.received(StreamKind(k));
  marks_.push_back(mark);
  // Rate over the span from the oldest poll still within ~1 s.
  while (marks_.size() > 2 && report.at_ns - marks_[1].at_ns >= kNsPerSecond)
    marks_.erase(marks_.begin());
  const Mark& oldest = marks_.front();
  const double span_s = double(report.at_ns - oldest.at_ns) * 1e-9;

  const auto recorder = hub.recorder();
  report.recording = recorder != nullptr;
  if (recorder) report.recorder_error = recorder->failure();
  for (std::size_t k = 0; k < kStreamKindCount; ++k) {
    const auto kind = StreamKind(k);
    StreamHealth h;
    h.kind = kind;
    h.name = std::string(stream_name(kind));
    h.nominal_rate_hz = schema_for(kind).nominal_rate_hz;
    h.rate_hz = span_s > 0.05 ? double(mark.received[k] - oldest.received[k]) / span_s : 0.0;
    const TimeNs last = hub.last_host_ns(kind);
    h.last_sample_age_ns = last < 0 ? -1 : report.at_ns - last;
    if (recorder) {
      const auto c = recorder->counters(kind);
      h.received = c.received;
      h.written = c.written;
      h.dropped = c.dropped;
      h.queue_depth = c.queue_depth;
      h.queue_capacity = c.queue_capacity;
    } else {
      h.received = mark.received[k];
    }
    report.streams.push_back(std::move(h));
  }
  return report;
}

}  // namespace seedumi
