#pragma once
// Turns one recorded episode into training samples, one tick at a time, with
// the sample contract (sample_contract.hpp) that the live policy client uses.
//
// Ticks: k = 0, 1, ... at t_k = t0 + k / fps (episode-relative host time, the
// clock of trims). t0 is the span's begin, moved later only as far as every
// stream a sample needs has started; a tick is emitted while t_k < span end
// and no needed stream has ended (nothing is extrapolated). At tick k:
//   image   the fisheye frame captured last at or before t_k (what a live
//           policy would have had), resized to the options' size, RGB
//   e_t     the state encoders (human or robot side) interpolated linearly
//           at t_k; a channel whose error flag is set is NaN and stays NaN
//   wrist   the wrist pose at t_k: position linear, orientation slerp;
//           RelativeToFirst is relative to the pose at t0
//   action  wrist pose and hand command (sample and hold) at t_k, or at
//           t_{k+1} with ActionTiming::NextTick
//   timestamp_s = k / fps (LeRobot's synthetic timestamps); the real tick and
//           frame times are kept beside it
//
// Streaming: rows are read from the file in blocks as the ticks advance and
// one video frame is decoded at a time, so memory does not grow with the
// episode (an external command stream is the caller's and is held whole).
//
// Holds the episode file open until destroyed (EpisodeReader: one open per
// file per process). One thread at a time (the video decoder has state).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/export/sample_contract.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/review/trim.hpp"
#include "core/stream/sample_sink.hpp"  // EncoderSide: where e_t comes from
#include "core/time/clock.hpp"

namespace seedumi {

// Where the action's hand command comes from.
enum class CommandSource : std::uint8_t {
  RecordedRobotCommands = 1,  // the robot_commands stream (teleoperation, replays)
  External,  // SamplerConfig::external_commands, e.g. P-/P+: the mapping run over e_t^(h)
};

// Hand commands computed outside the episode file, on the episode's clock:
// episode-relative host times (t_host_ns - start anchor), strictly increasing.
struct CommandStream {
  std::vector<TimeNs> t_ns;
  std::vector<JointVector> position_rad;
};

struct SamplerConfig {
  SampleOptions sample;
  // Episode-relative [begin, end): ReviewEpisode::trimmed_span(), or
  // effective_span(trim, duration). nullopt: the whole episode.
  std::optional<TimeSpan> span;
  // Where e_t (observation.state) comes from: Human, human_encoders (human
  // demos, P-/P+); Robot, robot_encoders (teleoperation and replays, T).
  EncoderSide state_source = EncoderSide::Human;
  CommandSource command_source = CommandSource::RecordedRobotCommands;
  CommandStream external_commands;  // CommandSource::External only
};

struct EpisodeSample {
  std::int64_t frame_index = 0;  // k, from 0 in every episode
  double timestamp_s = 0.0;      // k / fps
  TimeNs t_ns = 0;               // the tick's real time, episode-relative: t0 + k / fps
  TimeNs frame_t_ns = 0;         // capture time of the video frame used, episode-relative
  std::size_t fisheye_row = 0;   // that frame's row in the fisheye stream
  std::int64_t video_pts_us = 0;
  ObservationSample observation;
  ActionSample action;
};

// What the sampler met so far; for the export report.
struct SamplerStats {
  std::size_t samples = 0;
  std::size_t nan_state_samples = 0;   // e_t with a NaN channel (encoder error flags)
  std::size_t nan_action_samples = 0;  // a NaN in the action
  std::size_t repeated_frames = 0;     // ticks that got the previous tick's frame again
  std::size_t skipped_frames = 0;      // frames between two ticks' frames that no tick used
  std::size_t dropped_rows = 0;        // rows whose host time did not increase, skipped
};

class EpisodeSampler {
 public:
  // `folder`: a finished episode folder (episode.h5, fisheye.mp4).
  // FormatError naming the file and stream when a stream the samples need is
  // missing or empty (fisheye and its video, the state encoders, wrist_pose,
  // robot_commands for RecordedRobotCommands) or when no tick of the span has
  // every stream; IoError for a missing folder or file; ConfigError for bad
  // options, a span outside [0, inf) or empty, or an invalid external stream.
  static EpisodeSampler open(const std::filesystem::path& folder, SamplerConfig config);
  ~EpisodeSampler();
  EpisodeSampler(EpisodeSampler&&) noexcept;
  EpisodeSampler& operator=(EpisodeSampler&&) noexcept;
  EpisodeSampler(const EpisodeSampler&) = delete;
  EpisodeSampler& operator=(const EpisodeSampler&) = delete;

  const std::filesystem::path& episode_file() const;
  const std::string& uid() const;
  // As given, except external_commands.position_rad: moved into the sampler.
  const SamplerConfig& config() const;
  // [t0, t_last + 1): where the ticks lie, episode-relative.
  TimeSpan sampled_span() const;
  std::size_t sample_count() const;
  // The wrist pose at t0: RelativeToFirst poses are relative to it.
  const Pose& first_wrist_pose() const;

  // The next sample into `out` (its buffers are reused); false after the last.
  // FormatError when a frame does not decode.
  bool next(EpisodeSample& out);
  const SamplerStats& stats() const;

 private:
  struct Impl;
  explicit EpisodeSampler(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
