#include "core/teleop/teleop_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace seedumi {

std::string_view teleop_mapping_name(TeleopMapping mapping) {
  switch (mapping) {
    case TeleopMapping::Learned:
      return "learned";
    case TeleopMapping::SimIdealDebug:
      return "sim_ideal_debug";
  }
  return "unknown";
}

std::string_view teleop_state_name(TeleopState state) {
  switch (state) {
    case TeleopState::Idle:
      return "idle";
    case TeleopState::Running:
      return "running";
    case TeleopState::HumanStreamLost:
      return "human_stream_lost";
    case TeleopState::GuardStopped:
      return "guard_stopped";
    case TeleopState::EStopped:
      return "estopped";
    case TeleopState::Finished:
      return "finished";
  }
  return "unknown";
}

namespace {
constexpr TimeNs kUs = 1000;
constexpr std::size_t kFine = 1000;                           // [0, 1 ms) by 1 us
constexpr std::size_t kMid = 9900;                            // [1 ms, 100 ms) by 10 us
constexpr std::size_t kCoarse = 9900;                         // [100 ms, 10 s) by 1 ms
constexpr std::size_t kBuckets = kFine + kMid + kCoarse + 1;  // + one for longer
}  // namespace

LatencyRecorder::LatencyRecorder() : buckets_(kBuckets, 0) {}

std::size_t LatencyRecorder::bucket_of(TimeNs ns) {
  if (ns < 0) ns = 0;
  if (ns < 1000 * kUs) return static_cast<std::size_t>(ns / kUs);
  if (ns < 100 * kNsPerMs) return kFine + static_cast<std::size_t>((ns - kNsPerMs) / (10 * kUs));
  if (ns < 10 * kNsPerSecond)
    return kFine + kMid + static_cast<std::size_t>((ns - 100 * kNsPerMs) / kNsPerMs);
  return kBuckets - 1;
}

TimeNs LatencyRecorder::upper_edge_ns(std::size_t b) {
  if (b < kFine) return static_cast<TimeNs>(b + 1) * kUs;
  if (b < kFine + kMid) return kNsPerMs + static_cast<TimeNs>(b - kFine + 1) * 10 * kUs;
  if (b < kBuckets - 1)
    return 100 * kNsPerMs + static_cast<TimeNs>(b - kFine - kMid + 1) * kNsPerMs;
  return 10 * kNsPerSecond;
}

void LatencyRecorder::add(TimeNs latency_ns) {
  latency_ns = std::max<TimeNs>(latency_ns, 0);
  ++buckets_[bucket_of(latency_ns)];
  ++count_;
  max_ns_ = std::max(max_ns_, latency_ns);
}

void LatencyRecorder::clear() {
  std::fill(buckets_.begin(), buckets_.end(), 0);
  count_ = 0;
  max_ns_ = 0;
}

LatencySummary LatencyRecorder::summary() const {
  LatencySummary s;
  s.count = count_;
  if (count_ == 0) return s;
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  const auto rank_of = [&](double p) {
    return std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_))));
  };
  const std::uint64_t r50 = rank_of(0.50);
  const std::uint64_t r99 = rank_of(0.99);
  std::uint64_t seen = 0;
  bool have50 = false;
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    if (buckets_[b] == 0) continue;
    seen += buckets_[b];
    const double edge_ms = static_cast<double>(std::min(upper_edge_ns(b), max_ns_)) * 1e-6;
    if (!have50 && seen >= r50) {
      s.p50_ms = edge_ms;
      have50 = true;
    }
    if (seen >= r99) {
      s.p99_ms = edge_ms;
      break;
    }
  }
  s.max_ms = static_cast<double>(max_ns_) * 1e-6;
  return s;
}

std::string format_teleop_stats(const TeleopStats& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s, %s %s: sample->command p50 %.3f ms p99 %.3f ms (n %llu), "
                "command->response p50 %.2f ms p99 %.2f ms (n %llu), %llu stream losses",
                std::string(teleop_state_name(s.state)).c_str(),
                std::string(teleop_mapping_name(s.mapping)).c_str(), s.mapping_uid.c_str(),
                s.sample_to_command.p50_ms, s.sample_to_command.p99_ms,
                static_cast<unsigned long long>(s.sample_to_command.count),
                s.command_to_response.p50_ms, s.command_to_response.p99_ms,
                static_cast<unsigned long long>(s.command_to_response.count),
                static_cast<unsigned long long>(s.stream_losses));
  return buf;
}

}  // namespace seedumi
