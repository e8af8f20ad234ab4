#include "core/recorder/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>

#include "core/episode/episode_writer.hpp"
#include "core/errors.hpp"
#include "core/samples/stream_schema.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {
namespace {

constexpr auto kIdleSleep = std::chrono::milliseconds(2);

std::vector<StreamSchema> all_schemas() {
  std::vector<StreamSchema> schemas;
  for (std::size_t k = 0; k < kStreamKindCount; ++k) schemas.push_back(schema_for(StreamKind(k)));
  return schemas;
}

template <typename T, typename Fn>
std::size_t drain_into(SpscQueue<T>& queue, std::size_t max_rows, Fn&& fn) {
  std::size_t n = 0;
  while (n < max_rows) {
    auto item = queue.try_pop();
    if (!item) break;
    fn(*item);
    ++n;
  }
  return n;
}

}  // namespace

Recorder::Recorder(const std::filesystem::path& folder, EpisodeHeader header,
                   RecorderOptions options)
    : options_(std::move(options)),
      header_(std::move(header)),
      folder_(folder),
      human_queue_(options_.encoder_queue_rows),
      robot_queue_(options_.encoder_queue_rows),
      command_queue_(options_.command_queue_rows),
      joint_state_queue_(options_.joint_state_queue_rows),
      pose_queue_(options_.pose_queue_rows),
      frame_queue_(options_.frame_queue_frames),
      encoded_queue_(std::max<std::size_t>(256, options_.frame_queue_frames * 4)),
      event_queue_(options_.event_queue_rows) {
  const auto schemas = all_schemas();
  for (const auto& schema : schemas) batches_.emplace_back(schema);
  file_ = std::make_unique<EpisodeFileWriter>(folder_ / kEpisodeFile, header_, schemas);
  if (options_.video == VideoMode::Record) {
    video_ = std::make_unique<FragmentedMp4Writer>(folder_ / kVideoFile, options_.video_config);
    video_thread_ = std::thread([this] { run_video_writer(); });
  }
  table_thread_ = std::thread([this] { run_table_writer(); });
}

Recorder::~Recorder() {
  if (!stopped_) {
    try {
      stop();
    } catch (const std::exception&) {
      // Destructors must not throw; what was flushed stays for crash recovery.
    }
  }
}

template <typename T>
void Recorder::offer(StreamKind kind, SpscQueue<T>& queue, const T& sample) {
  auto& c = counter(kind);
  c.received.fetch_add(1, std::memory_order_relaxed);
  if (failed_.load(std::memory_order_relaxed) || !queue.try_push(sample)) {
    c.dropped.fetch_add(1, std::memory_order_relaxed);
  }
}

void Recorder::on_encoders(EncoderSide side, const EncoderSample& sample) {
  offer(stream_of(side), side == EncoderSide::Human ? human_queue_ : robot_queue_, sample);
}
void Recorder::on_command(const JointCommandSample& sample) {
  offer(StreamKind::RobotCommands, command_queue_, sample);
}
void Recorder::on_joint_state(const JointStateSample& sample) {
  offer(StreamKind::RobotJointState, joint_state_queue_, sample);
}
void Recorder::on_pose(const PoseSample& sample) {
  offer(StreamKind::WristPose, pose_queue_, sample);
}
void Recorder::on_frame(const FrameSample& sample) {
  if (!video_) {
    // Video off: frames are not part of this episode at all.
    return;
  }
  offer(StreamKind::Fisheye, frame_queue_, sample);
}
void Recorder::on_event(const EventSample& sample) {
  std::lock_guard lock(event_producer_mutex_);
  offer(StreamKind::Events, event_queue_, sample);
}

RecordingSink::LiveCounters Recorder::counters(StreamKind kind) const {
  const auto& c = counters_[static_cast<std::size_t>(kind)];
  LiveCounters out;
  out.received = c.received.load(std::memory_order_relaxed);
  out.dropped = c.dropped.load(std::memory_order_relaxed);
  out.written = c.written.load(std::memory_order_relaxed);
  switch (kind) {
    case StreamKind::HumanEncoders:
      out.queue_depth = human_queue_.size();
      out.queue_capacity = human_queue_.capacity();
      break;
    case StreamKind::RobotEncoders:
      out.queue_depth = robot_queue_.size();
      out.queue_capacity = robot_queue_.capacity();
      break;
    case StreamKind::RobotCommands:
      out.queue_depth = command_queue_.size();
      out.queue_capacity = command_queue_.capacity();
      break;
    case StreamKind::RobotJointState:
      out.queue_depth = joint_state_queue_.size();
      out.queue_capacity = joint_state_queue_.capacity();
      break;
    case StreamKind::WristPose:
      out.queue_depth = pose_queue_.size();
      out.queue_capacity = pose_queue_.capacity();
      break;
    case StreamKind::Fisheye:
      out.queue_depth = frame_queue_.size() + encoded_queue_.size();
      out.queue_capacity = frame_queue_.capacity();
      break;
    case StreamKind::Events:
      out.queue_depth = event_queue_.size();
      out.queue_capacity = event_queue_.capacity();
      break;
  }
  return out;
}

std::string Recorder::failure() const {
  std::lock_guard lock(failure_mutex_);
  return failure_;
}

void Recorder::fail(const std::string& what) {
  {
    std::lock_guard lock(failure_mutex_);
    if (failure_.empty()) failure_ = what;
  }
  failed_.store(true, std::memory_order_release);
}

std::size_t Recorder::drain_tables() {
  // Bounded per pass so one busy stream cannot starve the flush cadence.
  constexpr std::size_t kMaxRowsPerPass = 4096;
  std::size_t total = 0;
  const auto run = [&](StreamKind kind, auto& queue, auto&& add) {
    ColumnBatch& batch = batches_[static_cast<std::size_t>(kind)];
    batch.clear();  // keeps its capacity: no allocation per pass once warm
    const std::size_t n = drain_into(queue, kMaxRowsPerPass, [&](const auto& s) { add(batch, s); });
    if (n == 0) return;
    file_->append(static_cast<std::size_t>(kind), batch);
    counter(kind).written.fetch_add(n, std::memory_order_relaxed);
    total += n;
  };
  const auto plain = [](ColumnBatch& b, const auto& s) { append_row(b, s); };
  run(StreamKind::HumanEncoders, human_queue_, plain);
  run(StreamKind::RobotEncoders, robot_queue_, plain);
  run(StreamKind::RobotCommands, command_queue_, plain);
  run(StreamKind::RobotJointState, joint_state_queue_, plain);
  run(StreamKind::WristPose, pose_queue_, plain);
  run(StreamKind::Events, event_queue_, plain);
  run(StreamKind::Fisheye, encoded_queue_,
      [](ColumnBatch& b, const EncodedFrame& e) { append_row(b, e.frame, e.video_pts_us); });
  return total;
}

void Recorder::run_table_writer() {
  const TimeNs flush_ns = static_cast<TimeNs>(options_.flush_interval_ms) * kNsPerMs;
  TimeNs last_flush = monotonic_now_ns();
  // fdatasync through a descriptor of our own covers the whole inode, so the
  // video's completed fragments survive a power cut too, not only a kill.
  const int video_fd = video_ ? ::open((folder_ / kVideoFile).c_str(), O_RDONLY | O_CLOEXEC) : -1;
  try {
    for (;;) {
      const bool stopping = table_stop_.load(std::memory_order_acquire);
      if (options_.table_writer_pacer) options_.table_writer_pacer();
      const std::size_t n = drain_tables();
      const TimeNs now = monotonic_now_ns();
      if (now - last_flush >= flush_ns) {
        file_->flush();
        if (video_fd >= 0) ::fdatasync(video_fd);
        last_flush = now;
      }
      if (stopping && n == 0) break;  // stop was requested before this pass and nothing is left
      if (n == 0) std::this_thread::sleep_for(kIdleSleep);
    }
    file_->flush();
  } catch (const std::exception& e) {
    fail(std::string("episode file: ") + e.what());
  }
  if (video_fd >= 0) ::close(video_fd);
}

void Recorder::run_video_writer() {
  try {
    for (;;) {
      const bool stopping = video_stop_.load(std::memory_order_acquire);
      auto frame = frame_queue_.try_pop();
      if (!frame) {
        if (stopping) break;
        std::this_thread::sleep_for(kIdleSleep);
        continue;
      }
      if (!frame->bgr) continue;
      EncodedFrame encoded;
      encoded.video_pts_us =
          video_->write_frame(frame->bgr->data(), frame->width, frame->height, frame->t.host_ns);
      encoded.frame = std::move(*frame);
      encoded.frame.bgr.reset();
      // The table writer drains this queue every pass; waiting here never
      // touches a capture thread.
      while (!encoded_queue_.try_push(encoded)) {
        if (failed_.load(std::memory_order_acquire)) return;
        std::this_thread::sleep_for(kIdleSleep);
      }
    }
    video_->finish();
  } catch (const std::exception& e) {
    fail(std::string("video file: ") + e.what());
  }
}

EpisodeFooter Recorder::stop() {
  if (stopped_) throw Error("recorder for episode " + header_.episode_uid + " was already stopped");
  stopped_ = true;
  video_stop_.store(true, std::memory_order_release);
  if (video_thread_.joinable()) video_thread_.join();
  table_stop_.store(true, std::memory_order_release);
  if (table_thread_.joinable()) table_thread_.join();

  // After a write failure the queues may still hold samples: they were lost.
  const auto discard = [&](StreamKind kind, auto& queue) {
    while (queue.try_pop()) counter(kind).dropped.fetch_add(1, std::memory_order_relaxed);
  };
  discard(StreamKind::HumanEncoders, human_queue_);
  discard(StreamKind::RobotEncoders, robot_queue_);
  discard(StreamKind::RobotCommands, command_queue_);
  discard(StreamKind::RobotJointState, joint_state_queue_);
  discard(StreamKind::WristPose, pose_queue_);
  discard(StreamKind::Fisheye, frame_queue_);
  discard(StreamKind::Fisheye, encoded_queue_);
  discard(StreamKind::Events, event_queue_);

  EpisodeFooter footer;
  footer.end_monotonic_ns = monotonic_now_ns();
  footer.end_realtime_ns = realtime_now_ns();
  // A recorder that stopped on a write error holds what it flushed, like a crash would.
  footer.status = std::string(failed() ? kStatusRecovered : kStatusComplete);
  for (std::size_t k = 0; k < kStreamKindCount; ++k) {
    const auto c = counters(StreamKind(k));
    footer.streams.push_back(
        {std::string(stream_name(StreamKind(k))), c.received, c.written, c.dropped});
  }
  video_.reset();
  try {
    file_->close(footer);
  } catch (...) {
    // Let go of every HDF5 handle now: crash recovery must be able to open
    // the staged file in this very process, and a dangling file id would be
    // closed again by the library's exit handler.
    file_.reset();
    throw;
  }
  return footer;
}

}  // namespace seedumi
