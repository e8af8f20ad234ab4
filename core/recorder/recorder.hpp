#pragma once
// Records one episode. Capture threads call the SampleSink methods: each copies
// the sample into that stream's bounded queue and returns; a full queue counts
// a drop, it never waits. Two writer threads drain the queues: the table
// writer appends every stream to the HDF5 episode file and flushes it every
// flush_interval_ms; the video writer encodes fisheye frames into the
// fragmented MP4 and hands each frame's timestamps and pts to the table writer.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/episode/episode_header.hpp"
#include "core/samples/stream_schema.hpp"
#include "core/stream/spsc_queue.hpp"
#include "core/stream/stream_hub.hpp"
#include "core/video/video_writer.hpp"

namespace seedumi {

class EpisodeFileWriter;

enum class VideoMode : std::uint8_t { Record = 0, Off };

struct RecorderOptions {
  std::size_t encoder_queue_rows = 8192;  // per encoder stream, ~8 s at 1 kHz
  std::size_t command_queue_rows = 8192;
  std::size_t joint_state_queue_rows = 8192;
  std::size_t pose_queue_rows = 2048;
  std::size_t frame_queue_frames = 16;  // frames hold 1.9 MB each at 800x800
  std::size_t event_queue_rows = 1024;
  int flush_interval_ms = 100;  // the crash-loss bound for table streams rests on this
  VideoMode video = VideoMode::Record;
  VideoEncoderConfig video_config;
  // Called by the table writer before each drain. Tests use it to play a slow disk.
  std::function<void()> table_writer_pacer;
};

class Recorder final : public RecordingSink {
 public:
  // Opens the episode file (and the video file) in `folder` and starts the
  // writer threads. IoError / ConfigError if a file or the codec cannot be opened.
  Recorder(const std::filesystem::path& folder, EpisodeHeader header, RecorderOptions options);
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void on_encoders(EncoderSide side, const EncoderSample& sample) override;
  void on_command(const JointCommandSample& sample) override;
  void on_joint_state(const JointStateSample& sample) override;
  void on_pose(const PoseSample& sample) override;
  void on_frame(const FrameSample& sample) override;
  void on_event(const EventSample& sample) override;

  LiveCounters counters(StreamKind kind) const override;
  std::string failure() const override;
  bool failed() const { return failed_.load(std::memory_order_acquire); }

  // Drains what is queued, closes both files and returns the final counters;
  // after a write failure the footer's status is "recovered" and failure()
  // says why. Throws IoError when the files cannot be closed; whatever was
  // flushed stays readable in the folder and crash recovery takes it from there.
  EpisodeFooter stop();

 private:
  struct Counters {
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> dropped{0};
    std::atomic<std::uint64_t> written{0};
  };
  struct EncodedFrame {
    FrameSample frame;  // pixels released: only timestamps and index are kept
    std::int64_t video_pts_us = 0;
  };

  template <typename T>
  void offer(StreamKind kind, SpscQueue<T>& queue, const T& sample);
  void run_table_writer();
  void run_video_writer();
  std::size_t drain_tables();
  void fail(const std::string& what);
  Counters& counter(StreamKind kind) { return counters_[static_cast<std::size_t>(kind)]; }

  RecorderOptions options_;
  EpisodeHeader header_;
  std::filesystem::path folder_;
  std::unique_ptr<EpisodeFileWriter> file_;
  std::unique_ptr<FragmentedMp4Writer> video_;

  SpscQueue<EncoderSample> human_queue_;
  SpscQueue<EncoderSample> robot_queue_;
  SpscQueue<JointCommandSample> command_queue_;
  SpscQueue<JointStateSample> joint_state_queue_;
  SpscQueue<PoseSample> pose_queue_;
  SpscQueue<FrameSample> frame_queue_;
  SpscQueue<EncodedFrame> encoded_queue_;
  SpscQueue<EventSample> event_queue_;
  std::mutex event_producer_mutex_;  // events have several producers; the queue wants one

  std::array<Counters, kStreamKindCount> counters_;
  std::vector<ColumnBatch> batches_;  // one per stream, reused by the table writer
  std::atomic<bool> video_stop_{false};
  std::atomic<bool> table_stop_{false};
  std::atomic<bool> failed_{false};
  mutable std::mutex failure_mutex_;
  std::string failure_;
  bool stopped_ = false;
  std::thread table_thread_;
  std::thread video_thread_;
};

}  // namespace seedumi
