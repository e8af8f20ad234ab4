#include "core/export/episode_samples.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <system_error>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"
#include "core/video/video_reader.hpp"

namespace seedumi {
namespace {

// Rows read from the file per block: a few ticks' worth at 1 kHz, few reads.
constexpr std::size_t kBlockRows = 1024;

// Reads rows [begin, end) of a stream as episode-relative times and `width`
// doubles per row (appended to t and v).
using BlockLoader = std::function<void(std::size_t begin, std::size_t end, std::vector<TimeNs>& t,
                                       std::vector<double>& v)>;

// A sliding window over one stream: holds the last row at or before the
// current time and the rows after it up to the end of the last block read.
// Time only moves forward, so old rows are dropped and memory stays bounded.
class StreamWindow {
 public:
  StreamWindow(std::size_t rows, std::size_t width, BlockLoader load)
      : rows_(rows), width_(width), load_(std::move(load)) {}

  // Makes the window hold the last row at or before t (if any) and the row after it (if any).
  void advance_to(TimeNs t) {
    while (next_row_ < rows_ && (t_.size() == begin_ || t_.back() <= t)) load_block();
    const auto view = times();
    const auto at = index_at_or_before(view, t);
    if (at && *at > 0) begin_ += *at;
    if (begin_ > kBlockRows) compact();
  }
  std::span<const TimeNs> times() const { return std::span<const TimeNs>(t_).subspan(begin_); }
  std::span<const double> values() const {
    return std::span<const double>(v_).subspan(begin_ * width_);
  }
  std::size_t width() const { return width_; }
  // Stream row of window index i (rows with non-increasing time were skipped).
  std::size_t row_of(std::size_t i) const { return row_[begin_ + i]; }
  std::size_t dropped_rows() const { return dropped_; }

 private:
  void load_block() {
    const std::size_t end = std::min(rows_, next_row_ + kBlockRows);
    std::vector<TimeNs> t;
    std::vector<double> v;
    load_(next_row_, end, t, v);
    for (std::size_t i = 0; i < t.size(); ++i) {
      // Strictly increasing for the interpolation: a repeated host time adds nothing.
      if (!t_.empty() && t[i] <= t_.back()) {
        ++dropped_;
        continue;
      }
      t_.push_back(t[i]);
      row_.push_back(next_row_ + i);
      v_.insert(v_.end(), v.begin() + static_cast<std::ptrdiff_t>(i * width_),
                v.begin() + static_cast<std::ptrdiff_t>((i + 1) * width_));
    }
    next_row_ = end;
  }
  void compact() {
    t_.erase(t_.begin(), t_.begin() + static_cast<std::ptrdiff_t>(begin_));
    row_.erase(row_.begin(), row_.begin() + static_cast<std::ptrdiff_t>(begin_));
    v_.erase(v_.begin(), v_.begin() + static_cast<std::ptrdiff_t>(begin_ * width_));
    begin_ = 0;
  }

  std::size_t rows_;
  std::size_t width_;
  BlockLoader load_;
  std::size_t next_row_ = 0;
  std::size_t begin_ = 0;  // first live index of t_ / row_
  std::vector<TimeNs> t_;
  std::vector<std::size_t> row_;
  std::vector<double> v_;
  std::size_t dropped_ = 0;
};

struct StreamRange {
  std::string name;
  TimeNs first_ns = 0;
  TimeNs last_ns = 0;
};

std::string seconds(TimeNs t) {
  return format_seconds(t);
}

// A stream the samples need: present and with rows, or FormatError saying who needs it.
const StreamInfo& needed_stream(const EpisodeReader& reader, const std::string& stream,
                                const std::string& purpose) {
  if (!reader.has_stream(stream))
    throw FormatError(reader.file().string() + ": no " + stream + " stream (needed for " + purpose +
                      ")");
  const StreamInfo& info = reader.stream(stream);
  if (info.rows == 0)
    throw FormatError(reader.file().string() + ": stream " + stream + " has no rows (needed for " +
                      purpose + ")");
  return info;
}

std::vector<TimeNs> relative_times(const EpisodeReader& r, const std::string& stream,
                                   std::size_t begin, std::size_t end, TimeNs origin) {
  std::vector<TimeNs> t = r.read_int64(stream, "t_host_ns", begin, end);
  for (TimeNs& x : t) x -= origin;
  return t;
}

bool any_nan(std::span<const double> v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); });
}

Pose pose_at(const StreamWindow& w, TimeNs t) {
  const Bracket b = bracket_at(w.times(), t);
  const auto row = [&w](std::size_t i) {
    const double* p = w.values().data() + i * 7;
    return Pose{{p[0], p[1], p[2]}, {p[3], p[4], p[5], p[6]}};
  };
  if (b.lo == b.hi) {
    Pose p = row(b.lo);
    p.orientation_wxyz = normalized(p.orientation_wxyz);
    return p;
  }
  return interpolate_pose(row(b.lo), row(b.hi), b.alpha);
}

}  // namespace

struct EpisodeSampler::Impl {
  std::filesystem::path file;
  std::string uid;
  SamplerConfig config;
  std::unique_ptr<EpisodeReader> reader;
  std::unique_ptr<VideoReader> video;
  std::unique_ptr<StreamWindow> encoders;
  std::unique_ptr<StreamWindow> poses;
  std::unique_ptr<StreamWindow> frames;    // values: video_pts_us
  std::unique_ptr<StreamWindow> commands;  // recorded commands; null for External
  std::vector<double> external_values;     // External: rows * 20, flattened
  TimeNs t0_ns = 0;
  std::size_t count = 0;
  std::size_t next_k = 0;
  Pose first_pose;
  SamplerStats stats;
  std::optional<std::size_t> last_frame_row;
  // The frame decoded last, in the video reader's buffer; reused while ticks stay on it.
  const DecodedFrame* frame = nullptr;
  std::optional<ObservationBuilder> builder;  // keeps the undistort table and image buffers

  std::span<const TimeNs> command_times() const {
    return commands ? commands->times() : std::span<const TimeNs>(config.external_commands.t_ns);
  }
  std::span<const double> command_values() const {
    return commands ? commands->values() : std::span<const double>(external_values);
  }
  TimeNs tick(std::size_t k) const {
    return tick_time_ns(t0_ns, static_cast<std::int64_t>(k), config.sample.fps);
  }
  TimeNs action_time(std::size_t k) const {
    return config.sample.action_timing == ActionTiming::NextTick ? tick(k + 1) : tick(k);
  }
};

EpisodeSampler::EpisodeSampler(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EpisodeSampler::~EpisodeSampler() = default;
EpisodeSampler::EpisodeSampler(EpisodeSampler&&) noexcept = default;
EpisodeSampler& EpisodeSampler::operator=(EpisodeSampler&&) noexcept = default;

EpisodeSampler EpisodeSampler::open(const std::filesystem::path& folder, SamplerConfig config) {
  validate(config.sample);
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw IoError(folder.string() + ": episode folder not found");
  auto m = std::make_unique<Impl>();
  m->file = folder / kEpisodeFile;
  m->reader = std::make_unique<EpisodeReader>(EpisodeReader::open(m->file));
  const EpisodeReader& r = *m->reader;
  m->uid = r.header().header.episode_uid;
  const TimeNs origin = r.header().header.start_anchor.monotonic_ns;

  if (config.span) {
    if (config.span->begin_ns < 0 || config.span->end_ns <= config.span->begin_ns)
      throw ConfigError("episode " + m->uid + ": span [" + seconds(config.span->begin_ns) + ", " +
                        seconds(config.span->end_ns) + ") is empty or before the start");
  }

  std::vector<StreamRange> obs_streams;  // needed at t_k
  std::vector<StreamRange> act_streams;  // needed at the action time
  const auto range = [origin](const StreamInfo& info) {
    return StreamRange{info.schema.name, info.first_t_host_ns - origin,
                       info.last_t_host_ns - origin};
  };

  // State encoders; error flags make a channel NaN (as the mapping pipeline reads them).
  const std::string enc(stream_name(stream_of(config.state_source)));
  const StreamInfo& enc_info = needed_stream(r, enc, "the observation's encoder vector e_t");
  obs_streams.push_back(range(enc_info));
  m->encoders = std::make_unique<StreamWindow>(
      enc_info.rows, kJointCount,
      [&r, enc, origin](std::size_t b, std::size_t e, std::vector<TimeNs>& t,
                        std::vector<double>& v) {
        t = relative_times(r, enc, b, e, origin);
        v = r.read_float64(enc, "angle_rad", b, e);
        const std::vector<std::uint32_t> flags = r.read_uint32(enc, "error_flags", b, e);
        if (v.size() != t.size() * kJointCount)
          throw FormatError(r.file().string() + ": stream " + enc + " column angle_rad is not " +
                            std::to_string(kJointCount) + " wide");
        for (std::size_t i = 0; i < flags.size(); ++i)
          for (std::size_t j = 0; j < kJointCount; ++j)
            if ((flags[i] >> j) & 1U)
              v[i * kJointCount + j] = std::numeric_limits<double>::quiet_NaN();
      });

  // Wrist pose: always in the action, optionally in the observation.
  const StreamInfo& pose_info = needed_stream(r, "wrist_pose", "the wrist pose of the action");
  act_streams.push_back(range(pose_info));
  if (config.sample.wrist_in_observation == WristInObservation::Included)
    obs_streams.push_back(range(pose_info));
  m->poses = std::make_unique<StreamWindow>(
      pose_info.rows, 7,
      [&r, origin](std::size_t b, std::size_t e, std::vector<TimeNs>& t, std::vector<double>& v) {
        t = relative_times(r, "wrist_pose", b, e, origin);
        const std::vector<double> p = r.read_float64("wrist_pose", "position_m", b, e);
        const std::vector<double> q = r.read_float64("wrist_pose", "orientation_wxyz", b, e);
        v.resize(t.size() * 7);
        for (std::size_t i = 0; i < t.size(); ++i) {
          std::copy_n(p.begin() + static_cast<std::ptrdiff_t>(i * 3), 3,
                      v.begin() + static_cast<std::ptrdiff_t>(i * 7));
          std::copy_n(q.begin() + static_cast<std::ptrdiff_t>(i * 4), 4,
                      v.begin() + static_cast<std::ptrdiff_t>(i * 7 + 3));
        }
      });

  // Hand commands.
  if (config.command_source == CommandSource::RecordedRobotCommands) {
    const StreamInfo& cmd_info = needed_stream(
        r, "robot_commands",
        "the action's hand command with CommandSource::RecordedRobotCommands; a human demo "
        "needs External commands from a mapping");
    act_streams.push_back(range(cmd_info));
    m->commands = std::make_unique<StreamWindow>(
        cmd_info.rows, kJointCount,
        [&r, origin](std::size_t b, std::size_t e, std::vector<TimeNs>& t, std::vector<double>& v) {
          t = relative_times(r, "robot_commands", b, e, origin);
          v = r.read_float64("robot_commands", "position_rad", b, e);
        });
  } else {
    const CommandStream& ext = config.external_commands;
    if (ext.t_ns.empty() || ext.t_ns.size() != ext.position_rad.size())
      throw ConfigError("episode " + m->uid + ": the external command stream has " +
                        std::to_string(ext.t_ns.size()) + " times and " +
                        std::to_string(ext.position_rad.size()) + " commands");
    require_strictly_increasing(ext.t_ns, "episode " + m->uid + ": external commands");
    act_streams.push_back({"external commands", ext.t_ns.front(), ext.t_ns.back()});
  }

  // Frames and their video.
  const StreamInfo& frame_info = needed_stream(r, "fisheye", "the observation image");
  obs_streams.push_back(range(frame_info));
  const std::filesystem::path video_file = folder / kVideoFile;
  if (!std::filesystem::exists(video_file, ec))
    throw FormatError(video_file.string() + ": no video file (needed for the observation image)");
  m->video = std::make_unique<VideoReader>(video_file);
  const SampleOptions& so = config.sample;
  if (so.projection == ImageProjection::Pinhole &&
      (m->video->width() != so.lens.width || m->video->height() != so.lens.height))
    throw ConfigError("episode " + m->uid + ": its fisheye video is " +
                      std::to_string(m->video->width()) + "x" + std::to_string(m->video->height()) +
                      " but the undistort lens describes " + std::to_string(so.lens.width) + "x" +
                      std::to_string(so.lens.height) + " frames (a lens from another rig?)");
  m->builder.emplace(so);
  m->frames = std::make_unique<StreamWindow>(
      frame_info.rows, 1,
      [&r, origin](std::size_t b, std::size_t e, std::vector<TimeNs>& t, std::vector<double>& v) {
        t = relative_times(r, "fisheye", b, e, origin);
        const std::vector<std::int64_t> pts = r.read_int64("fisheye", "video_pts_us", b, e);
        v.assign(pts.begin(), pts.end());  // exact below 2^53 us
      });

  // Where every needed stream has data.
  TimeNs t0 = config.span ? config.span->begin_ns : 0;
  TimeNs end = config.span ? config.span->end_ns : std::numeric_limits<TimeNs>::max();
  TimeNs obs_last = std::numeric_limits<TimeNs>::max();
  TimeNs act_last = std::numeric_limits<TimeNs>::max();
  for (const StreamRange& s : obs_streams) {
    t0 = std::max(t0, s.first_ns);
    obs_last = std::min(obs_last, s.last_ns);
  }
  for (const StreamRange& s : act_streams) {
    t0 = std::max(t0, s.first_ns);
    act_last = std::min(act_last, s.last_ns);
  }
  m->config = std::move(config);
  m->t0_ns = t0;
  while (true) {
    const TimeNs t = m->tick(m->count);
    if (t >= end || t > obs_last || m->action_time(m->count) > act_last) break;
    ++m->count;
  }
  if (m->count == 0) {
    std::string ranges;
    for (const auto* list : {&obs_streams, &act_streams})
      for (const StreamRange& s : *list)
        ranges += "; " + s.name + " " + seconds(s.first_ns) + " .. " + seconds(s.last_ns);
    throw FormatError(m->file.string() + ": no sample tick in the span [" +
                      seconds(m->config.span ? m->config.span->begin_ns : 0) + ", " +
                      (m->config.span ? seconds(m->config.span->end_ns) : std::string("end")) +
                      ") where every needed stream has data" + ranges);
  }
  if (m->config.command_source == CommandSource::External) {
    std::vector<JointVector>& rows = m->config.external_commands.position_rad;
    m->external_values.reserve(rows.size() * kJointCount);
    for (const JointVector& row : rows)
      m->external_values.insert(m->external_values.end(), row.begin(), row.end());
    rows = {};  // held once, flattened
  }
  m->poses->advance_to(m->t0_ns);
  m->first_pose = pose_at(*m->poses, m->t0_ns);
  return EpisodeSampler(std::move(m));
}

const std::filesystem::path& EpisodeSampler::episode_file() const {
  return impl_->file;
}
const std::string& EpisodeSampler::uid() const {
  return impl_->uid;
}
const SamplerConfig& EpisodeSampler::config() const {
  return impl_->config;
}
TimeSpan EpisodeSampler::sampled_span() const {
  return {impl_->t0_ns, impl_->tick(impl_->count - 1) + 1};
}
std::size_t EpisodeSampler::sample_count() const {
  return impl_->count;
}
const Pose& EpisodeSampler::first_wrist_pose() const {
  return impl_->first_pose;
}
const SamplerStats& EpisodeSampler::stats() const {
  return impl_->stats;
}

bool EpisodeSampler::next(EpisodeSample& out) {
  Impl& m = *impl_;
  if (m.next_k >= m.count) return false;
  const std::size_t k = m.next_k;
  const SampleOptions& o = m.config.sample;
  const TimeNs t = m.tick(k);
  const TimeNs t_act = m.action_time(k);

  // The frame: the last captured at or before the tick (t0 >= the first frame).
  m.frames->advance_to(t);
  const std::size_t f = *frame_index_at(m.frames->times(), t);
  const std::size_t frame_row = m.frames->row_of(f);
  const auto pts_us = static_cast<std::int64_t>(std::llround(m.frames->values()[f]));
  if (m.last_frame_row && *m.last_frame_row == frame_row) {
    ++m.stats.repeated_frames;
  } else {
    if (m.last_frame_row && frame_row > *m.last_frame_row + 1)
      m.stats.skipped_frames += frame_row - *m.last_frame_row - 1;
    m.frame = &m.video->frame_at(pts_us);
    // A recovered episode can list frames its video lost: never substitute another frame.
    if (m.frame->pts_us != pts_us)
      throw FormatError(m.video->path().string() + ": fisheye row " + std::to_string(frame_row) +
                        " (pts " + std::to_string(pts_us) + " us) is not in the video");
    m.last_frame_row = frame_row;
  }

  ObservationInputs in;
  m.encoders->advance_to(t);
  interpolate_linear(m.encoders->times(), m.encoders->values(), kJointCount, t, in.encoders_rad);
  m.poses->advance_to(t);
  in.wrist_pose = pose_at(*m.poses, t);
  in.first_wrist_pose = m.first_pose;
  in.frame = {m.frame->bgr.data(), m.frame->width, m.frame->height, 0, PixelOrder::Bgr};
  m.builder->build(in, out.observation);

  ActionInputs act;
  m.poses->advance_to(t_act);
  act.wrist_pose = pose_at(*m.poses, t_act);
  act.first_wrist_pose = m.first_pose;
  if (m.commands) m.commands->advance_to(t_act);
  if (!sample_and_hold(m.command_times(), m.command_values(), kJointCount, t_act,
                       act.hand_command_rad))
    throw FormatError(m.file.string() + ": no hand command at or before " + seconds(t_act));
  build_action(act, o, out.action);

  out.frame_index = static_cast<std::int64_t>(k);
  out.timestamp_s = static_cast<double>(k) / o.fps;
  out.t_ns = t;
  out.frame_t_ns = m.frames->times()[f];
  out.fisheye_row = frame_row;
  out.video_pts_us = pts_us;

  ++m.stats.samples;
  if (any_nan(in.encoders_rad) || any_nan(out.observation.wrist_pose)) ++m.stats.nan_state_samples;
  if (any_nan(out.action.values)) ++m.stats.nan_action_samples;
  m.stats.dropped_rows = m.encoders->dropped_rows() + m.poses->dropped_rows() +
                         m.frames->dropped_rows() + (m.commands ? m.commands->dropped_rows() : 0);
  ++m.next_k;
  return true;
}

}  // namespace seedumi
