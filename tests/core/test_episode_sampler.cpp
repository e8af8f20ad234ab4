// The episode sampler end to end: an episode written with the project's own
// writers, sampled at 30 fps and checked against values computed from its
// rows, and one recorded through the real recorder, sampled over its review
// trim. The math under it: test_export_samples.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/episode/episode_writer.hpp"
#include "core/errors.hpp"
#include "core/export/episode_samples.hpp"
#include "core/export/resample.hpp"
#include "core/export/sample_contract.hpp"
#include "core/review/review_episode.hpp"
#include "core/samples/stream_schema.hpp"
#include "core/storage/episode_store.hpp"
#include "core/video/video_writer.hpp"
#include "tests/core/review_test_episode.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;

namespace {

// --- end to end ---------------------------------------------------------
//
// A 2 s episode whose values are known functions of episode-relative time
// t (s), so every sample can be checked against arithmetic, not the code:
//   human_encoders  1 kHz from 5 ms:  e_j = 0.01 j + 0.5 t   (rows at 510 and
//                                      511 ms flag channel 3)
//   robot_encoders  1 kHz from 5 ms:  e_j = 0.02 j - 0.25 t
//   robot_commands  100 Hz from 2 ms: q_j = 0.001 i + 0.1 j (row i)
//   wrist_pose      200 Hz from 1 ms: p = (0.1 t, -0.2 t, 0.3), R = Rz(0.5 t)
//   fisheye         60 frames every 33.4 ms from 10 ms, 64x64 flat BGR
//                   (16 + (i % 14) * 16, 128, 224)

constexpr TimeNs kMs = 1'000'000;
constexpr TimeNs kOrigin = 7'000'000'000;  // the episode's start anchor (monotonic)
constexpr int kFrameCount = 60;
constexpr TimeNs kFrameFirst = 10 * kMs;
constexpr TimeNs kFramePeriod = 33'400'000;

double secs(TimeNs t_rel) {
  return static_cast<double>(t_rel) * 1e-9;
}
std::uint8_t blue_of(std::size_t frame) {
  return static_cast<std::uint8_t>(16 + (frame % 14) * 16);
}

enum class WithStreams : std::uint8_t { All = 1, HumanDemoWithoutVideo };

void write_episode(const std::filesystem::path& folder, WithStreams with) {
  std::filesystem::create_directories(folder);
  EpisodeHeader h;
  h.episode_uid = "ep-samples";
  h.session_uid = "session-1";
  h.kind = "teleop";
  h.start_anchor = ClockAnchor{kOrigin, 1'781'240'000'000'000'000};
  std::vector<StreamSchema> schemas{schema_for(StreamKind::HumanEncoders),
                                    schema_for(StreamKind::WristPose),
                                    schema_for(StreamKind::Fisheye)};
  const bool all = with == WithStreams::All;
  if (all) {
    schemas.push_back(schema_for(StreamKind::RobotEncoders));
    schemas.push_back(schema_for(StreamKind::RobotCommands));
  }
  EpisodeFileWriter writer(folder / kEpisodeFile, h, schemas);

  ColumnBatch human(writer.streams()[0]);
  ColumnBatch robot(schemas[0]);
  for (std::size_t i = 0; i < 2000; ++i) {
    const TimeNs t = 5 * kMs + static_cast<TimeNs>(i) * kMs;
    EncoderSample e;
    e.t = {kNoDeviceTime, kOrigin + t};
    EncoderSample r = e;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      e.angle_rad[j] = 0.01 * double(j) + 0.5 * secs(t);
      r.angle_rad[j] = 0.02 * double(j) - 0.25 * secs(t);
    }
    if (t == 510 * kMs || t == 511 * kMs) e.error_flags = 1u << 3;
    append_row(human, e);
    append_row(robot, r);
  }
  writer.append(0, human);

  ColumnBatch poses(writer.streams()[1]);
  for (std::size_t i = 0; i < 400; ++i) {
    const TimeNs t = 1 * kMs + static_cast<TimeNs>(i) * 5 * kMs;
    PoseSample p;
    p.t = {kNoDeviceTime, kOrigin + t};
    p.position_m = {0.1 * secs(t), -0.2 * secs(t), 0.3};
    p.orientation_wxyz = {std::cos(0.25 * secs(t)), 0.0, 0.0,
                          std::sin(0.25 * secs(t))};  // Rz(0.5 t)
    append_row(poses, p);
  }
  writer.append(1, poses);

  ColumnBatch frames(writer.streams()[2]);
  std::unique_ptr<FragmentedMp4Writer> video;
  if (all) {
    VideoEncoderConfig config;
    config.width = 64;
    config.height = 64;
    video = std::make_unique<FragmentedMp4Writer>(folder / kVideoFile, config);
  }
  std::vector<std::uint8_t> bgr(64 * 64 * 3);
  for (std::size_t i = 0; i < kFrameCount; ++i) {
    const TimeNs t = kFrameFirst + static_cast<TimeNs>(i) * kFramePeriod;
    for (std::size_t p = 0; p < 64 * 64; ++p) {
      bgr[p * 3 + 0] = blue_of(i);
      bgr[p * 3 + 1] = 128;
      bgr[p * 3 + 2] = 224;
    }
    FrameSample f;
    f.t = {kNoDeviceTime, kOrigin + t};
    f.frame_index = i;
    f.width = 64;
    f.height = 64;
    const std::int64_t pts = video ? video->write_frame(bgr.data(), 64, 64, kOrigin + t)
                                   : static_cast<std::int64_t>(i) * 33'400;
    append_row(frames, f, pts);
  }
  if (video) video->finish();
  writer.append(2, frames);

  if (all) {
    writer.append(3, robot);
    ColumnBatch commands(writer.streams()[4]);
    for (std::size_t i = 0; i < 200; ++i) {
      JointCommandSample c;
      c.t = {kNoDeviceTime, kOrigin + 2 * kMs + static_cast<TimeNs>(i) * 10 * kMs};
      for (std::size_t j = 0; j < kJointCount; ++j)
        c.position_rad[j] = 0.001 * double(i) + 0.1 * double(j);
      append_row(commands, c);
    }
    writer.append(4, commands);
  }
  EpisodeFooter footer;
  footer.end_monotonic_ns = kOrigin + 2100 * kMs;
  footer.end_realtime_ns = h.start_anchor.to_realtime(footer.end_monotonic_ns);
  writer.close(footer);
}

// Expected values, from the formulas above.
double human_e(std::size_t j, TimeNs t) {
  return 0.01 * double(j) + 0.5 * secs(t);
}
double robot_e(std::size_t j, TimeNs t) {
  return 0.02 * double(j) - 0.25 * secs(t);
}
double command(std::size_t j, TimeNs t) {
  const auto row = static_cast<double>((t - 2 * kMs) / (10 * kMs));  // held: last at or before
  return 0.001 * row + 0.1 * double(j);
}
std::size_t frame_at(TimeNs t) {
  return static_cast<std::size_t>((t - kFrameFirst) / kFramePeriod);
}
// Wrist pose at t relative to the pose at t0, by hand: R0^T (p - p0), Rz(0.5 (t - t0)).
std::vector<double> relative_wrist(TimeNs t, TimeNs t0) {
  const double d = secs(t) - secs(t0);
  const double th0 = 0.5 * secs(t0);
  const double dx = 0.1 * d, dy = -0.2 * d;
  return {std::cos(th0) * dx + std::sin(th0) * dy,
          -std::sin(th0) * dx + std::cos(th0) * dy,
          0.0,
          0.0,
          0.0,
          0.5 * d};
}

class ExportEpisodeSamples : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("seedumi-samples");
    write_episode(dir_->path() / "full", WithStreams::All);
    write_episode(dir_->path() / "partial", WithStreams::HumanDemoWithoutVideo);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path full() { return dir_->path() / "full"; }
  static std::filesystem::path partial() { return dir_->path() / "partial"; }
  static test::TempDir* dir_;
};
test::TempDir* ExportEpisodeSamples::dir_ = nullptr;

TEST_F(ExportEpisodeSamples, WholeEpisodeAtThirtyFps) {
  SamplerConfig config;  // defaults: human e_t, recorded commands, axis-angle, relative, 224 px
  EpisodeSampler sampler = EpisodeSampler::open(full(), config);
  EXPECT_EQ(sampler.uid(), "ep-samples");
  // t0: the first frame (10 ms) is the last stream to start; the last tick
  // must not pass the last frame (10 + 59 * 33.4 = 1980.6 ms): ticks 0..59.
  const TimeNs t0 = kFrameFirst;
  ASSERT_EQ(sampler.sample_count(), 60u);
  EXPECT_EQ(sampler.sampled_span().begin_ns, t0);

  EpisodeSample s;
  std::size_t k = 0;
  std::size_t nan_ticks = 0;
  while (sampler.next(s)) {
    const TimeNs t = t0 + static_cast<TimeNs>(std::llround(double(k) * 1e9 / 30.0));
    SCOPED_TRACE("k = " + std::to_string(k));
    EXPECT_EQ(s.frame_index, static_cast<std::int64_t>(k));
    EXPECT_DOUBLE_EQ(s.timestamp_s, double(k) / 30.0);
    EXPECT_EQ(s.t_ns, t);
    // Frame: the last captured at or before the tick.
    EXPECT_EQ(s.fisheye_row, frame_at(t));
    EXPECT_EQ(s.frame_t_ns, kFrameFirst + static_cast<TimeNs>(frame_at(t)) * kFramePeriod);
    EXPECT_LE(s.frame_t_ns, t);
    // Image: 224 x 224 RGB, red first; blue tells which frame it is.
    const ObservationSample& o = s.observation;
    ASSERT_EQ(o.image_width, 224);
    ASSERT_EQ(o.image_height, 224);
    ASSERT_EQ(o.image_rgb.size(), 224u * 224u * 3u);
    const std::size_t centre = (112 * 224 + 112) * 3;
    EXPECT_NEAR(o.image_rgb[centre + 0], 224, 4);
    EXPECT_NEAR(o.image_rgb[centre + 1], 128, 4);
    EXPECT_NEAR(o.image_rgb[centre + 2], blue_of(frame_at(t)), 6);  // neighbours: 16 apart
    // e_t, interpolated; channel 3 is NaN only at the tick on the flagged rows.
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (j == 3 && std::isnan(o.encoders_rad[j])) {
        ++nan_ticks;
        EXPECT_EQ(t, 510 * kMs);
        continue;
      }
      EXPECT_NEAR(o.encoders_rad[j], human_e(j, t), 1e-12) << "joint " << j;
    }
    EXPECT_TRUE(o.wrist_pose.empty());
    // Action: wrist relative to the first tick, then the held command.
    ASSERT_EQ(s.action.values.size(), 26u);
    const auto wrist = relative_wrist(t, t0);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(s.action.values[i], wrist[i], 1e-12) << i;
    for (std::size_t j = 0; j < kJointCount; ++j)
      EXPECT_NEAR(s.action.values[6 + j], command(j, t), 1e-12) << "joint " << j;
    ++k;
  }
  EXPECT_EQ(k, 60u);
  EXPECT_EQ(nan_ticks, 1u);
  EXPECT_EQ(sampler.stats().samples, 60u);
  EXPECT_EQ(sampler.stats().nan_state_samples, 1u);
  EXPECT_EQ(sampler.stats().nan_action_samples, 0u);
  // 33.4 ms frames against 33.3 ms ticks: one frame is shown twice.
  EXPECT_EQ(sampler.stats().repeated_frames, 1u);
  EXPECT_FALSE(sampler.next(s));
}

TEST_F(ExportEpisodeSamples, TrimRobotSideRot6dAndNextTick) {
  SamplerConfig config;
  config.span = TimeSpan{300 * kMs, 900 * kMs};
  config.state_source = EncoderSide::Robot;
  config.sample.wrist_rotation = WristRotation::Rot6d;
  config.sample.wrist_in_observation = WristInObservation::Included;
  config.sample.action_timing = ActionTiming::NextTick;
  config.sample.image_width = 32;
  config.sample.image_height = 16;
  EpisodeSampler sampler = EpisodeSampler::open(full(), config);
  // 300 + 33.33 k < 900: k < 18.
  ASSERT_EQ(sampler.sample_count(), 18u);
  EXPECT_EQ(sampler.sampled_span().begin_ns, 300 * kMs);
  EXPECT_NEAR(sampler.first_wrist_pose().position_m[0], 0.03, 1e-12);

  EpisodeSample s;
  for (std::size_t k = 0; sampler.next(s); ++k) {
    SCOPED_TRACE("k = " + std::to_string(k));
    const TimeNs t = 300 * kMs + static_cast<TimeNs>(std::llround(double(k) * 1e9 / 30.0));
    const TimeNs t_next = 300 * kMs + static_cast<TimeNs>(std::llround(double(k + 1) * 1e9 / 30.0));
    EXPECT_EQ(s.t_ns, t);
    EXPECT_DOUBLE_EQ(s.timestamp_s, double(k) / 30.0);
    EXPECT_EQ(s.observation.image_rgb.size(), 32u * 16u * 3u);
    const auto state = s.observation.state();
    ASSERT_EQ(state.size(), 29u);
    for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_NEAR(state[j], robot_e(j, t), 1e-12);
    // Wrist in the state at t: relative position, then Rz(0.5 (t - t0)) as rot6d columns.
    const auto w = relative_wrist(t, 300 * kMs);
    const double a = w[5];
    const std::vector<double> want{w[0], w[1],         w[2],        std::cos(a), std::sin(a),
                                   0.0,  -std::sin(a), std::cos(a), 0.0};
    for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(state[20 + i], want[i], 1e-12) << i;
    // Action at the next tick.
    ASSERT_EQ(s.action.values.size(), 29u);
    const auto wn = relative_wrist(t_next, 300 * kMs);
    EXPECT_NEAR(s.action.values[0], wn[0], 1e-12);
    EXPECT_NEAR(s.action.values[3], std::cos(wn[5]), 1e-12);
    for (std::size_t j = 0; j < kJointCount; ++j)
      EXPECT_NEAR(s.action.values[9 + j], command(j, t_next), 1e-12);
  }
  EXPECT_EQ(sampler.stats().samples, 18u);
  EXPECT_EQ(state_names(config.sample).size(), 29u);
}

TEST_F(ExportEpisodeSamples, ExternalCommandsAbsoluteFrame) {
  SamplerConfig config;
  config.span = TimeSpan{100 * kMs, 400 * kMs};
  config.command_source = CommandSource::External;
  config.sample.wrist_frame = WristFrame::Absolute;
  // A P+-like stream: 1 kHz from 50 ms, command j = 0.2 j - t.
  for (TimeNs t = 50 * kMs; t < 1000 * kMs; t += kMs) {
    config.external_commands.t_ns.push_back(t);
    JointVector q{};
    for (std::size_t j = 0; j < kJointCount; ++j) q[j] = 0.2 * double(j) - secs(t);
    config.external_commands.position_rad.push_back(q);
  }
  EpisodeSampler sampler = EpisodeSampler::open(full(), config);
  ASSERT_EQ(sampler.sample_count(), 9u);  // 100 + 33.33 k < 400
  EpisodeSample s;
  for (std::size_t k = 0; sampler.next(s); ++k) {
    const TimeNs t = 100 * kMs + static_cast<TimeNs>(std::llround(double(k) * 1e9 / 30.0));
    const TimeNs held = (t / kMs) * kMs;  // the last 1 ms row at or before t
    for (std::size_t j = 0; j < kJointCount; ++j)
      EXPECT_NEAR(s.action.values[6 + j], 0.2 * double(j) - secs(held), 1e-12) << k;
    // Absolute: the recorded pose itself.
    EXPECT_NEAR(s.action.values[0], 0.1 * secs(t), 1e-12) << k;
    EXPECT_NEAR(s.action.values[1], -0.2 * secs(t), 1e-12) << k;
    EXPECT_NEAR(s.action.values[2], 0.3, 1e-12) << k;
    EXPECT_NEAR(s.action.values[5], 0.5 * secs(t), 1e-12) << k;
  }
}

void expect_format_error(const std::filesystem::path& folder, const SamplerConfig& config,
                         const std::vector<std::string>& words) {
  try {
    EpisodeSampler::open(folder, config);
    ADD_FAILURE() << "opened";
  } catch (const FormatError& e) {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " / " << w;
  }
}

TEST_F(ExportEpisodeSamples, MissingStreamsAndEmptySpansAreNamed) {
  SamplerConfig config;
  const std::string file = (partial() / kEpisodeFile).string();
  expect_format_error(partial(), config, {file, "robot_commands"});
  config.state_source = EncoderSide::Robot;
  expect_format_error(partial(), config, {file, "robot_encoders"});
  config.state_source = EncoderSide::Human;
  config.command_source = CommandSource::External;
  config.external_commands.t_ns = {0, 1'000'000'000};
  config.external_commands.position_rad.resize(2);
  expect_format_error(partial(), config, {kVideoFile, "no video file"});

  SamplerConfig late;
  late.span = TimeSpan{1990 * kMs, 2000 * kMs};  // after the last frame
  expect_format_error(full(), late, {"no sample tick", "fisheye"});

  SamplerConfig bad;
  bad.span = TimeSpan{500 * kMs, 500 * kMs};
  EXPECT_THROW(EpisodeSampler::open(full(), bad), ConfigError);
  bad.span.reset();
  bad.command_source = CommandSource::External;  // without commands
  EXPECT_THROW(EpisodeSampler::open(full(), bad), ConfigError);
  EXPECT_THROW(EpisodeSampler::open(dir_->path() / "absent", SamplerConfig{}), IoError);
}

// An episode recorded through the real recorder (paced feed, flat frames of
// level frame_level(i)), sampled over the trim ReviewEpisode reports: the
// sampler agrees with the review's frames and the file's rows.
TEST(ExportRecordedEpisode, SamplesTheReviewTrimOfARecording) {
  test::TempDir dir("seedumi-samples-rec");
  test::ReviewDataRoot root(dir.path());
  const std::string uid = root.record(1.5);
  ReviewEpisode review = ReviewEpisode::open(root.folder(uid));
  review.set_trim(TrimSpan{400 * kMs, 1200 * kMs});
  const TimeSpan span = review.trimmed_span();

  SamplerConfig config;
  config.span = span;
  config.command_source = CommandSource::RecordedRobotCommands;
  EpisodeSampler sampler = EpisodeSampler::open(root.folder(uid), config);
  EXPECT_EQ(sampler.sampled_span().begin_ns, span.begin_ns);  // the trim start
  EXPECT_EQ(sampler.sample_count(), 24u);                     // 400 + 33.3 k < 1200
  const JointTrack* human = review.track(ReviewTrack::HumanEncoders);
  ASSERT_NE(human, nullptr);
  EpisodeSample s;
  while (sampler.next(s)) {
    SCOPED_TRACE("k = " + std::to_string(s.frame_index));
    EXPECT_TRUE(span.contains(s.t_ns));
    const auto frame = review.frame_at(s.t_ns);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(s.fisheye_row, *frame);
    EXPECT_EQ(s.video_pts_us, review.frames()[*frame].video_pts_us);
    // The same picture the review decodes (flat frames: the means agree), and
    // the frame's known level within the codec's error (levels are 8 apart).
    const double mean = test::mean_level(s.observation.image_rgb);
    EXPECT_NEAR(mean, test::mean_level(review.decode_frame(*frame).bgr), 0.5);
    EXPECT_NEAR(mean, test::frame_level(review.frames()[*frame].frame_index), 3.9);
    // e_t lies between the two recorded rows around the tick (float track: 1e-6).
    const std::size_t lo = *human->row_at_or_before(s.t_ns);
    const JointVector a = human->row(lo);
    const JointVector b = human->row(std::min(lo + 1, human->rows() - 1));
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_GE(s.observation.encoders_rad[j], std::min(a[j], b[j]) - 1e-6) << j;
      EXPECT_LE(s.observation.encoders_rad[j], std::max(a[j], b[j]) + 1e-6) << j;
    }
  }
  EXPECT_EQ(sampler.stats().samples, 24u);
}

}  // namespace
