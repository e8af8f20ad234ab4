#pragma once
// One episode loaded for review: the joint streams read into memory once (the
// traces, the discrepancy and the 3D hand all read them at any time without
// touching the file again), the fisheye frame table, the operator's marks and
// the video's keyframe index, so a seek decodes from the nearest keyframe.
// Every time here is episode-relative: host time minus the episode's start
// anchor (the clock of catalog trims).
//
// One ReviewEpisode belongs to one thread at a time (the video decoder has state).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/episode/episode_header.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/review/trim.hpp"
#include "core/samples/samples.hpp"
#include "core/video/video_reader.hpp"

namespace seedumi {

// A joint stream in memory. Values are float: the views draw floats, and
// single precision (7 digits) is far below the encoders' 14-bit resolution;
// it halves the memory and the copy time of a long episode.
struct JointTrack {
  std::string stream;  // e.g. "human_encoders"
  std::size_t width = kJointCount;
  std::vector<TimeNs> t_ns;       // episode-relative host time, non-decreasing
  std::vector<float> values_rad;  // row-major, t_ns.size() rows of `width`
  std::size_t rows() const { return t_ns.size(); }
  // The last row with t <= t_ns; nullopt before the first row.
  std::optional<std::size_t> row_at_or_before(TimeNs t_ns) const;
  // The first row with t >= t_ns (rows() when none).
  std::size_t first_row_at_or_after(TimeNs t_ns) const;
  JointVector row(std::size_t index) const;
};

// Which joint streams a review reads.
enum class ReviewTrack : std::uint8_t { HumanEncoders = 0, RobotEncoders, RobotJointState };
inline constexpr std::size_t kReviewTrackCount = 3;

struct ReviewFrame {
  TimeNs t_ns = 0;  // episode-relative host time of the frame
  std::int64_t frame_index = 0;
  std::int64_t video_pts_us = 0;
};

struct ReviewMarker {
  TimeNs t_ns = 0;
  std::string text;
};

// Where the open time went, for the benchmark.
struct ReviewOpenTimings {
  double manifest_ms = 0.0;
  double tables_ms = 0.0;  // HDF5 reads and conversion
  double video_ms = 0.0;   // the video index (overlaps the tables: its own thread)
  double total_ms = 0.0;
};

// Sizes: every file's size against manifest.json (a truncated or replaced copy
// is named before anything parses it; HDF5's Fletcher32 and the video decoder
// catch flipped bits in what is read). Full: the CRC-32 of every file too,
// which reads every byte (seconds for a long episode).
enum class ManifestCheck : std::uint8_t { Sizes = 0, Full };

class ReviewEpisode {
 public:
  // `folder` is a finished episode folder (episode.h5, manifest.json, and
  // fisheye.mp4 when the episode has video). IoError / FormatError with a
  // message naming the file for a missing folder, a missing or corrupt
  // episode file, a manifest mismatch, or an episode without any sample.
  // A video that cannot be read does not stop the review: video_problem()
  // says why and the traces stay available.
  static ReviewEpisode open(const std::filesystem::path& folder,
                            ManifestCheck check = ManifestCheck::Sizes);
  ~ReviewEpisode();
  ReviewEpisode(ReviewEpisode&&) noexcept;
  ReviewEpisode& operator=(ReviewEpisode&&) noexcept;
  ReviewEpisode(const ReviewEpisode&) = delete;
  ReviewEpisode& operator=(const ReviewEpisode&) = delete;

  const std::filesystem::path& folder() const;
  const EpisodeFileHeader& header() const;
  const std::string& uid() const { return header().header.episode_uid; }
  // From the start anchor to the footer's end (or the last sample when the
  // footer is missing).
  TimeNs duration_ns() const;
  const ReviewOpenTimings& open_timings() const;

  // nullptr when the episode has no such stream (or it has no rows).
  // HumanEncoders and RobotEncoders are read by open(); RobotJointState, which
  // no view shows at open, on the first call that asks for it (it reopens the
  // file then: tens of ms for a 5-minute episode). When that read fails the
  // track is nullptr and track_problem() says why.
  const JointTrack* track(ReviewTrack which) const;
  // Empty unless reading the track on first use failed.
  const std::string& track_problem(ReviewTrack which) const;
  // Pose at time: the joint angles of the last sample at or before t_ns
  // (nullopt before the first sample or without the stream). For views that
  // follow the playhead, such as the 3D hand.
  std::optional<JointVector> joints_at(ReviewTrack which, TimeNs t_ns) const;

  const std::vector<ReviewFrame>& frames() const;
  // The frame on screen at t_ns: the last frame at or before it (the first
  // frame for a time before it). nullopt without frames.
  std::optional<std::size_t> frame_at(TimeNs t_ns) const;
  // Operator marks recorded with the episode (events of kind mark).
  const std::vector<ReviewMarker>& recorded_marks() const;

  bool has_video() const;
  const std::string& video_problem() const;  // empty when the video opened (or there is none)
  // Decodes frames()[frame] from the nearest keyframe at or before it.
  // ConfigError without video or for an index out of range; FormatError when
  // the data does not decode.
  DecodedFrame decode_frame(std::size_t frame);

  // The catalog's trim, validated against this episode (ConfigError otherwise),
  // and the span every consumer keeps.
  void set_trim(const TrimSpan& trim);
  const TrimSpan& trim() const;
  TimeSpan trimmed_span() const { return effective_span(trim(), duration_ns()); }

 private:
  struct Impl;
  explicit ReviewEpisode(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
