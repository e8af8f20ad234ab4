#pragma once
// Plays a recorded episode back into a SampleSink as if its devices were
// live: every stream keeps its recorded relative timing (scaled by a speed
// factor), host timestamps are re-based to the moment each sample is due
// now, device timestamps are kept as recorded. Pause, resume, seek and speed
// changes apply at once. Two threads: one for the table streams (HDF5), one
// that decodes fisheye frames, so a slow decode never delays the encoders.
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/episode/episode_reader.hpp"
#include "drivers/interfaces/device.hpp"

namespace seedumi {

class VideoReader;
namespace replay_detail {
class ReplayClock;
}

// A set of streams, by kind.
class StreamSet {
 public:
  static StreamSet all() { return StreamSet((1u << kStreamKindCount) - 1u); }
  static StreamSet none() { return StreamSet(0); }
  static StreamSet of(std::initializer_list<StreamKind> kinds) {
    StreamSet set;
    for (auto kind : kinds) set = set.with(kind);
    return set;
  }
  StreamSet() = default;
  StreamSet with(StreamKind kind) const { return StreamSet(bits_ | bit(kind)); }
  StreamSet with(StreamSet other) const { return StreamSet(bits_ | other.bits_); }
  bool contains(StreamKind kind) const { return (bits_ & bit(kind)) != 0; }
  bool empty() const { return bits_ == 0; }
  bool operator==(const StreamSet&) const = default;

 private:
  explicit StreamSet(std::uint32_t bits) : bits_(bits) {}
  static std::uint32_t bit(StreamKind kind) { return 1u << static_cast<unsigned>(kind); }
  std::uint32_t bits_ = 0;
};

enum class ReplayEnd : std::uint8_t { Stop = 0, Loop };
// Drop: a frame whose successor is already due is skipped (a live camera's
// behaviour when the consumer falls behind; counted in status). Keep: every
// frame is decoded and delivered, late if need be.
enum class LateFrames : std::uint8_t { Drop = 0, Keep };

struct ReplayOptions {
  double speed = 1.0;  // > 0; 2.0 plays twice as fast
  ReplayEnd end = ReplayEnd::Stop;
  LateFrames late_frames = LateFrames::Drop;
  StreamSet streams = StreamSet::all();
};

class EpisodeReplaySource final : public Device {
 public:
  // `episode` is an episode folder (episode.h5, plus fisheye.mp4 when it has
  // frames) or the episode.h5 file itself. Opens and checks everything here:
  // IoError (missing, unreadable) or FormatError (corrupt, foreign, torn
  // streams, a video that does not decode), each naming the file. ConfigError
  // for a speed that is not > 0.
  EpisodeReplaySource(const std::filesystem::path& episode, SampleSink& sink,
                      ReplayOptions options = {});
  ~EpisodeReplaySource() override;
  EpisodeReplaySource(const EpisodeReplaySource&) = delete;
  EpisodeReplaySource& operator=(const EpisodeReplaySource&) = delete;

  std::string name() const override;
  void start() override;  // plays from the current position
  void stop() override;   // keeps the position; start() resumes from it
  DeviceStatus status() const override;

  void pause();
  void resume();
  bool paused() const;
  // Position in the episode, ns after its first sample; clamped to [0, duration].
  void seek(TimeNs position_ns);
  void set_speed(double speed);  // ConfigError unless > 0
  double speed() const;
  TimeNs position_ns() const;
  TimeNs duration_ns() const { return duration_ns_; }
  bool finished() const;
  std::uint64_t loops() const;

  // Streams to play; only while stopped (ConfigError otherwise). Streams the
  // episode does not have are ignored.
  void set_streams(StreamSet streams);
  StreamSet streams() const { return options_.streams; }
  const ReplayOptions& options() const { return options_; }

  const std::filesystem::path& episode_file() const { return file_; }
  const EpisodeFileHeader& header() const;
  bool has_stream(StreamKind kind) const;
  std::size_t recorded_rows(StreamKind kind) const;
  std::uint64_t played(StreamKind kind) const;
  std::uint64_t frames_skipped() const { return frames_skipped_.load(); }
  int video_width() const { return video_width_; }
  int video_height() const { return video_height_; }

 private:
  struct TableCursor;
  void run_tables(std::uint64_t generation);
  void run_frames(std::uint64_t generation);
  int active_threads() const;
  void fail(const std::string& what);

  std::filesystem::path file_;
  std::filesystem::path video_file_;
  SampleSink& sink_;
  ReplayOptions options_;
  std::unique_ptr<EpisodeReader> reader_;  // used by the table thread only once started
  std::unique_ptr<VideoReader> video_;     // used by the frame thread only once started
  std::vector<FrameRow> frames_;
  std::size_t frames_missing_from_video_ = 0;
  int video_width_ = 0;
  int video_height_ = 0;
  TimeNs origin_host_ns_ = 0;  // the episode's first host timestamp: position 0
  TimeNs duration_ns_ = 0;
  std::unique_ptr<replay_detail::ReplayClock> clock_;

  std::array<std::atomic<std::uint64_t>, kStreamKindCount> played_{};
  std::atomic<std::uint64_t> frames_skipped_{0};
  mutable std::mutex control_mutex_;  // start/stop/set_streams
  bool running_ = false;
  bool started_ = false;
  mutable std::mutex failure_mutex_;
  std::string failure_;
  std::thread table_thread_;
  std::thread frame_thread_;
};

}  // namespace seedumi
