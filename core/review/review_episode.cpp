#include "core/review/review_episode.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <future>
#include <system_error>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"
#include "core/storage/manifest.hpp"

namespace seedumi {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// When a track is read: Open ones before open() returns (the traces and the
// discrepancy show them at once); FirstUse ones on the first track() call
// that asks (no view shows the robot's joint state at open, and it is a third
// of the bytes).
enum class TrackLoad : std::uint8_t { Open = 0, FirstUse };

struct TrackSpec {
  ReviewTrack which;
  const char* stream;
  const char* column;
  TrackLoad load;
};
constexpr std::array<TrackSpec, kReviewTrackCount> kTracks{{
    {ReviewTrack::HumanEncoders, "human_encoders", "angle_rad", TrackLoad::Open},
    {ReviewTrack::RobotEncoders, "robot_encoders", "angle_rad", TrackLoad::Open},
    {ReviewTrack::RobotJointState, "robot_joint_state", "position_rad", TrackLoad::FirstUse},
}};

void check_manifest(const std::filesystem::path& folder, ManifestCheck check) {
  const Manifest manifest = read_manifest(folder);
  if (check == ManifestCheck::Full) {
    verify_manifest(folder, manifest);
    return;
  }
  for (const ManifestEntry& entry : manifest.files) {
    const std::filesystem::path file = folder / entry.name;
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(file, ec);
    if (ec)
      throw IoError(file.string() + ": listed in the manifest but cannot be read: " + ec.message());
    if (bytes != entry.digest.bytes) {
      throw FormatError(file.string() + ": size is " + std::to_string(bytes) +
                        " bytes, manifest says " + std::to_string(entry.digest.bytes) +
                        " (truncated or replaced)");
    }
  }
}

JointTrack read_track(const EpisodeReader& reader, const TrackSpec& spec, TimeNs origin_ns) {
  JointTrack track;
  track.stream = spec.stream;
  const std::size_t rows = reader.stream(spec.stream).rows;
  const std::vector<std::int64_t> t = reader.read_int64(spec.stream, "t_host_ns", 0, rows);
  // Narrowed to float by HDF5 as it reads: no float64 copy to allocate and convert.
  track.values_rad = reader.read_float64_as_float(spec.stream, spec.column, 0, rows);
  if (track.values_rad.size() != rows * kJointCount) {
    throw FormatError(reader.file().string() + ": stream " + spec.stream + " column " +
                      spec.column + " is not " + std::to_string(kJointCount) + " wide");
  }
  track.t_ns.resize(rows);
  std::transform(t.begin(), t.end(), track.t_ns.begin(),
                 [origin_ns](std::int64_t x) { return x - origin_ns; });
  return track;
}

struct VideoOpen {
  std::unique_ptr<VideoReader> reader;
  std::string problem;
  double ms = 0.0;
};

VideoOpen open_video(const std::filesystem::path& file) {
  const auto t0 = std::chrono::steady_clock::now();
  VideoOpen out;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    out.problem = file.string() + ": no video file";
  } else {
    try {
      out.reader = std::make_unique<VideoReader>(file);
    } catch (const Error& e) {
      out.problem = e.what();
    }
  }
  out.ms = ms_since(t0);
  return out;
}

}  // namespace

std::optional<std::size_t> JointTrack::row_at_or_before(TimeNs t) const {
  const auto it = std::upper_bound(t_ns.begin(), t_ns.end(), t);
  if (it == t_ns.begin()) return std::nullopt;
  return static_cast<std::size_t>(it - t_ns.begin()) - 1;
}

std::size_t JointTrack::first_row_at_or_after(TimeNs t) const {
  return static_cast<std::size_t>(std::lower_bound(t_ns.begin(), t_ns.end(), t) - t_ns.begin());
}

JointVector JointTrack::row(std::size_t index) const {
  JointVector out{};
  const float* r = values_rad.data() + index * width;
  for (std::size_t j = 0; j < kJointCount && j < width; ++j) out[j] = r[j];
  return out;
}

struct ReviewEpisode::Impl {
  std::filesystem::path folder;
  EpisodeFileHeader header;
  TimeNs duration_ns = 0;
  ReviewOpenTimings timings;
  // Filled at open, or on first use for the FirstUse tracks (hence mutable:
  // track() is const; one thread at a time, see the header).
  mutable std::array<std::optional<JointTrack>, kReviewTrackCount> tracks;
  mutable std::array<bool, kReviewTrackCount> pending{};  // FirstUse, not read yet
  mutable std::array<std::string, kReviewTrackCount> problems;

  // Reopens the file for a FirstUse track: sequentially, on the caller's
  // thread, so this process never has the file open twice at once.
  void load_pending(std::size_t index) const;
  std::vector<ReviewFrame> frames;
  std::vector<ReviewMarker> marks;
  std::unique_ptr<VideoReader> video;
  std::string video_problem;
  TrimSpan trim;
};

ReviewEpisode::ReviewEpisode(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReviewEpisode::~ReviewEpisode() = default;
ReviewEpisode::ReviewEpisode(ReviewEpisode&&) noexcept = default;
ReviewEpisode& ReviewEpisode::operator=(ReviewEpisode&&) noexcept = default;

ReviewEpisode ReviewEpisode::open(const std::filesystem::path& folder, ManifestCheck check) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw IoError(folder.string() + ": episode folder not found");
  }
  auto impl = std::make_unique<Impl>();
  impl->folder = folder;
  check_manifest(folder, check);
  impl->timings.manifest_ms = ms_since(t0);

  // The video index (a demux of the whole file) and the HDF5 reads are
  // independent: build the index on a second thread while the tables load.
  const std::filesystem::path video_file = folder / kVideoFile;
  auto video = std::async(std::launch::async, [video_file] { return open_video(video_file); });

  const auto t_tables = std::chrono::steady_clock::now();
  try {
    const EpisodeReader reader = EpisodeReader::open(folder / kEpisodeFile);
    impl->header = reader.header();
    const TimeNs origin = impl->header.header.start_anchor.monotonic_ns;
    TimeNs last_ns = 0;
    for (const StreamInfo& info : reader.streams()) {
      if (info.rows > 0) last_ns = std::max(last_ns, info.last_t_host_ns - origin);
    }
    impl->duration_ns = impl->header.footer ? impl->header.footer->end_monotonic_ns - origin : 0;
    impl->duration_ns = std::max(impl->duration_ns, last_ns + 1);
    for (const TrackSpec& spec : kTracks) {
      if (!reader.has_stream(spec.stream) || reader.stream(spec.stream).rows == 0) continue;
      const auto index = static_cast<std::size_t>(spec.which);
      if (spec.load == TrackLoad::FirstUse) {
        impl->pending[index] = true;
      } else {
        impl->tracks[index] = read_track(reader, spec, origin);
      }
    }
    const char* fisheye = "fisheye";
    if (reader.has_stream(fisheye)) {
      const auto rows = reader.read_frames(fisheye, 0, reader.stream(fisheye).rows);
      impl->frames.reserve(rows.size());
      for (const FrameRow& r : rows) {
        impl->frames.push_back({r.t.host_ns - origin, r.frame_index, r.video_pts_us});
      }
    }
    const char* events = "events";
    if (reader.has_stream(events)) {
      for (const EventSample& e : reader.read_events(events, 0, reader.stream(events).rows)) {
        if (e.kind == EventKind::Mark) impl->marks.push_back({e.t.host_ns - origin, e.text});
      }
    }
    if (last_ns <= 0 && impl->frames.empty() && !impl->tracks[0] && !impl->tracks[1]) {
      throw FormatError((folder / kEpisodeFile).string() +
                        ": the episode has no samples to review");
    }
  } catch (...) {
    video.wait();  // never leave the thread running past the folder's lifetime
    throw;
  }
  impl->timings.tables_ms = ms_since(t_tables);

  VideoOpen v = video.get();
  impl->video = std::move(v.reader);
  impl->video_problem = std::move(v.problem);
  impl->timings.video_ms = v.ms;
  if (!impl->video && impl->frames.empty())
    impl->video_problem.clear();  // no camera: nothing missing
  if (impl->video && impl->frames.empty()) {
    impl->video_problem =
        (folder / kEpisodeFile).string() + ": no fisheye frame table for the video";
    impl->video.reset();
  }
  impl->timings.total_ms = ms_since(t0);
  return ReviewEpisode(std::move(impl));
}

const std::filesystem::path& ReviewEpisode::folder() const {
  return impl_->folder;
}
const EpisodeFileHeader& ReviewEpisode::header() const {
  return impl_->header;
}
TimeNs ReviewEpisode::duration_ns() const {
  return impl_->duration_ns;
}
const ReviewOpenTimings& ReviewEpisode::open_timings() const {
  return impl_->timings;
}

void ReviewEpisode::Impl::load_pending(std::size_t index) const {
  pending[index] = false;
  const TrackSpec& spec = kTracks[index];
  try {
    const EpisodeReader reader = EpisodeReader::open(folder / kEpisodeFile);
    tracks[index] = read_track(reader, spec, header.header.start_anchor.monotonic_ns);
  } catch (const Error& e) {
    problems[index] = std::string("stream ") + spec.stream + ": " + e.what();
  }
}

const JointTrack* ReviewEpisode::track(ReviewTrack which) const {
  const auto index = static_cast<std::size_t>(which);
  if (impl_->pending[index]) impl_->load_pending(index);
  const auto& t = impl_->tracks[index];
  return t ? &*t : nullptr;
}

const std::string& ReviewEpisode::track_problem(ReviewTrack which) const {
  return impl_->problems[static_cast<std::size_t>(which)];
}

std::optional<JointVector> ReviewEpisode::joints_at(ReviewTrack which, TimeNs t_ns) const {
  const JointTrack* t = track(which);
  if (t == nullptr) return std::nullopt;
  const auto row = t->row_at_or_before(t_ns);
  if (!row) return std::nullopt;
  return t->row(*row);
}

const std::vector<ReviewFrame>& ReviewEpisode::frames() const {
  return impl_->frames;
}

std::optional<std::size_t> ReviewEpisode::frame_at(TimeNs t_ns) const {
  const auto& f = impl_->frames;
  if (f.empty()) return std::nullopt;
  const auto it = std::upper_bound(f.begin(), f.end(), t_ns,
                                   [](TimeNs t, const ReviewFrame& r) { return t < r.t_ns; });
  return it == f.begin() ? 0 : static_cast<std::size_t>(it - f.begin()) - 1;
}

const std::vector<ReviewMarker>& ReviewEpisode::recorded_marks() const {
  return impl_->marks;
}
bool ReviewEpisode::has_video() const {
  return impl_->video != nullptr;
}
const std::string& ReviewEpisode::video_problem() const {
  return impl_->video_problem;
}

DecodedFrame ReviewEpisode::decode_frame(std::size_t frame) {
  if (!impl_->video) {
    throw ConfigError("episode " + uid() + " has no readable video" +
                      (impl_->video_problem.empty() ? "" : ": " + impl_->video_problem));
  }
  if (frame >= impl_->frames.size()) {
    throw ConfigError("episode " + uid() + ": frame " + std::to_string(frame) + " out of range (" +
                      std::to_string(impl_->frames.size()) + " frames)");
  }
  return impl_->video->decode_at(impl_->frames[frame].video_pts_us);
}

void ReviewEpisode::set_trim(const TrimSpan& trim) {
  validate_trim(trim, impl_->duration_ns, uid());
  impl_->trim = trim;
}

const TrimSpan& ReviewEpisode::trim() const {
  return impl_->trim;
}

}  // namespace seedumi
