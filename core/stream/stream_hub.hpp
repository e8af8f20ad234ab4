#pragma once
// The hub every driver pushes into. It fans out to (a) the recorder of the
// episode in progress, if any, and (b) fixed-size live histories the GUI reads
// on its display timer. It never blocks a capture thread.
#include <array>
#include <atomic>
#include <memory>
#include <mutex>

#include "core/stream/live_history.hpp"
#include "core/stream/sample_sink.hpp"
#include "core/stream/stream_health.hpp"

namespace seedumi {

// What the hub needs from a recorder: a sink plus its counters.
class RecordingSink : public SampleSink {
 public:
  struct LiveCounters {
    std::uint64_t received = 0;
    std::uint64_t written = 0;
    std::uint64_t dropped = 0;
    std::size_t queue_depth = 0;
    std::size_t queue_capacity = 0;
  };
  virtual LiveCounters counters(StreamKind kind) const = 0;
  virtual std::string failure() const = 0;  // empty while healthy
};

struct LatestFrame {
  FrameSample frame;  // frame.bgr is null until the first frame
  std::uint64_t frames_received = 0;
};

class StreamHub final : public SampleSink {
 public:
  explicit StreamHub(std::size_t history_rows = 16384);

  void on_encoders(EncoderSide side, const EncoderSample& sample) override;
  void on_command(const JointCommandSample& sample) override;
  void on_joint_state(const JointStateSample& sample) override;
  void on_pose(const PoseSample& sample) override;
  void on_frame(const FrameSample& sample) override;
  void on_event(const EventSample& sample) override;

  void attach_recorder(std::shared_ptr<RecordingSink> recorder);
  std::shared_ptr<RecordingSink> detach_recorder();
  std::shared_ptr<RecordingSink> recorder() const { return recorder_.load(); }

  // Live views. Encoder and command histories hold 20 channels (rad); joint
  // state holds 40 (20 positions in rad, then 20 efforts in N.m); pose holds 7.
  const LiveHistory& history(StreamKind kind) const;
  LatestFrame latest_frame() const;

  std::uint64_t received(StreamKind kind) const;
  TimeNs last_host_ns(StreamKind kind) const;

 private:
  struct StreamState {
    std::unique_ptr<LiveHistory> history;
    std::atomic<std::uint64_t> received{0};
    std::atomic<TimeNs> last_host_ns{-1};
  };
  StreamState& state(StreamKind kind) { return streams_[static_cast<std::size_t>(kind)]; }
  const StreamState& state(StreamKind kind) const {
    return streams_[static_cast<std::size_t>(kind)];
  }
  void count(StreamKind kind, TimeNs host_ns);

  std::array<StreamState, kStreamKindCount> streams_;
  std::atomic<std::shared_ptr<RecordingSink>> recorder_;
  mutable std::mutex frame_mutex_;  // guards latest_frame_ only (a pointer swap, never I/O)
  std::mutex event_mutex_;          // events arrive from several operator threads
  LatestFrame latest_frame_;
};

// Turns successive polls of the hub into a health report with measured rates.
class HealthMonitor {
 public:
  HealthReport poll(const StreamHub& hub);

 private:
  struct Mark {
    TimeNs at_ns = 0;
    std::array<std::uint64_t, kStreamKindCount> received{};
  };
  std::vector<Mark> marks_;  // recent polls, oldest first, about one second's worth
};

}  // namespace seedumi
