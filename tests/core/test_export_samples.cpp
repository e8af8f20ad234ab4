// The sample contract and the resampling under it: hand-computed values for
// the math (interpolation, hold, slerp, rotation representations, relative
// poses, resize), and an episode written with the project's own writers,
// sampled at 30 fps and checked against values computed from its rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/episode/episode_writer.hpp"
#include "core/errors.hpp"
#include "core/export/episode_samples.hpp"
#include "core/export/image_resize.hpp"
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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

Quaternion about_z(double angle_rad) {
  return {std::cos(angle_rad / 2), 0.0, 0.0, std::sin(angle_rad / 2)};
}
Quaternion about_x(double angle_rad) {
  return {std::cos(angle_rad / 2), std::sin(angle_rad / 2), 0.0, 0.0};
}

void expect_quat_near(const Quaternion& got, const Quaternion& want, double tol = 1e-12) {
  // q and -q are one rotation: compare up to sign.
  const double sign =
      got[0] * want[0] + got[1] * want[1] + got[2] * want[2] + got[3] * want[3] < 0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(sign * got[i], want[i], tol) << "component " << i;
}

template <typename A, typename B>
void expect_all_near(const A& got, const B& want, double tol = 1e-12) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "index " << i;
}

// --- interpolation, hold, ticks -------------------------------------------

TEST(ExportResample, LinearInterpolationIsClampedAndKeepsNaN) {
  const std::vector<TimeNs> t{0, 10, 20};
  // Two channels; channel 1 is NaN (an encoder error) at t = 10.
  const std::vector<double> v{0.0, 100.0, 10.0, kNaN, 20.0, 300.0};
  const struct {
    TimeNs query;
    double ch0;
    double ch1;  // NaN: expected NaN
  } cases[] = {
      {-5, 0.0, 100.0},                                        // before the first row: clamped
      {0, 0.0, 100.0},  {5, 5.0, kNaN},                        // blends with the NaN row
      {10, 10.0, kNaN},                                        // exactly the NaN row
      {15, 15.0, kNaN}, {20, 20.0, 300.0}, {25, 20.0, 300.0},  // after the last: clamped
  };
  for (const auto& c : cases) {
    std::vector<double> out(2);
    interpolate_linear(t, v, 2, c.query, out);
    EXPECT_DOUBLE_EQ(out[0], c.ch0) << "t = " << c.query;
    if (std::isnan(c.ch1)) {
      EXPECT_TRUE(std::isnan(out[1])) << "t = " << c.query;
    } else {
      EXPECT_DOUBLE_EQ(out[1], c.ch1) << "t = " << c.query;
    }
  }
  const std::vector<double> clean{0.0, 100.0, 10.0, 200.0, 20.0, 300.0};
  const std::vector<TimeNs> queries{3, 15, 19};
  expect_all_near(interpolate_linear(t, clean, 2, queries),
                  std::vector<double>{3.0, 130.0, 15.0, 250.0, 19.0, 290.0});
}

TEST(ExportResample, SampleAndHoldTakesTheLatestRowAtOrBefore) {
  const std::vector<TimeNs> t{0, 10, 20};
  const std::vector<double> v{1.0, 2.0, 3.0};
  const struct {
    TimeNs query;
    bool held;
    double value;
  } cases[] = {{-1, false, 0.0}, {0, true, 1.0},  {9, true, 1.0},
               {10, true, 2.0},  {19, true, 2.0}, {1000, true, 3.0}};
  for (const auto& c : cases) {
    std::vector<double> out{0.0};
    EXPECT_EQ(sample_and_hold(t, v, 1, c.query, out), c.held) << "t = " << c.query;
    EXPECT_EQ(out[0], c.value) << "t = " << c.query;
  }
}

TEST(ExportResample, TicksFramesAndMonotonicity) {
  EXPECT_EQ(tick_time_ns(0, 0, 30.0), 0);
  EXPECT_EQ(tick_time_ns(0, 1, 30.0), 33'333'333);
  EXPECT_EQ(tick_time_ns(0, 2, 30.0), 66'666'667);
  EXPECT_EQ(tick_time_ns(0, 3, 30.0), 100'000'000);
  EXPECT_EQ(tick_time_ns(500, 9000, 30.0), 300'000'000'500);  // computed, not accumulated
  EXPECT_THROW(tick_time_ns(0, 1, 0.0), ConfigError);

  const std::vector<TimeNs> frames{100, 133, 166};
  EXPECT_EQ(frame_index_at(frames, 99), std::nullopt);
  EXPECT_EQ(frame_index_at(frames, 100), 0u);
  EXPECT_EQ(frame_index_at(frames, 132), 0u);
  EXPECT_EQ(frame_index_at(frames, 133), 1u);
  EXPECT_EQ(frame_index_at(frames, 10'000), 2u);

  EXPECT_NO_THROW(require_strictly_increasing(frames, "fisheye"));
  const std::vector<TimeNs> repeated{1, 2, 2};
  try {
    require_strictly_increasing(repeated, "commands");
    FAIL() << "a repeated time was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("commands"), std::string::npos) << e.what();
  }
}

// --- rotations ------------------------------------------------------------

TEST(ExportResample, SlerpHalfwayToNinetyAboutZIsFortyFive) {
  const Quaternion identity{1, 0, 0, 0};
  const Quaternion q = slerp(identity, about_z(kPi / 2), 0.5);
  // cos 22.5 deg, sin 22.5 deg.
  expect_quat_near(q, {0.92387953251128674, 0.0, 0.0, 0.38268343236508978});
  // -q1 is the same rotation: the shorter arc gives the same answer.
  const Quaternion neg = about_z(kPi / 2);
  const Quaternion q_neg = slerp(identity, {-neg[0], -neg[1], -neg[2], -neg[3]}, 0.5);
  expect_quat_near(q_neg, q);
  // A third of 90 deg about x is 30 deg about x; the ends are exact.
  expect_quat_near(slerp(identity, about_x(kPi / 2), 1.0 / 3.0), about_x(kPi / 6));
  expect_quat_near(slerp(identity, about_x(kPi / 2), 0.0), identity);
  expect_quat_near(slerp(identity, about_x(kPi / 2), 1.0), about_x(kPi / 2));
  // Nearly equal quaternions (the lerp branch) stay unit length.
  const Quaternion near = slerp(identity, about_z(1e-9), 0.5);
  EXPECT_NEAR(near[0] * near[0] + near[3] * near[3], 1.0, 1e-15);
}

TEST(ExportResample, AxisAngleTable) {
  const struct {
    Quaternion q;
    Vec3 rotvec;
  } cases[] = {
      {{1, 0, 0, 0}, {0, 0, 0}},
      {about_z(kPi / 4), {0, 0, kPi / 4}},
      {about_x(-kPi / 3), {-kPi / 3, 0, 0}},
      {{0, 0, 1, 0}, {0, kPi, 0}},                            // 180 deg about y
      {{-std::cos(0.1), 0, 0, -std::sin(0.1)}, {0, 0, 0.2}},  // w < 0: same rotation
      {about_z(2e-10), {0, 0, 2e-10}},                        // tiny angle
      {{2, 0, 0, 0}, {0, 0, 0}},                              // not unit: normalised first
  };
  for (const auto& c : cases) {
    const Vec3 got = axis_angle(c.q);
    expect_all_near(got, c.rotvec, 1e-12);
    expect_quat_near(quaternion_from_axis_angle(got), normalized(c.q));
  }
}

TEST(ExportResample, Rot6dIsTheFirstTwoColumns) {
  const double h = std::sqrt(0.5);
  // 45 deg about z: R = [[c, -s, 0], [s, c, 0], [0, 0, 1]].
  expect_all_near(rot6d(about_z(kPi / 4)), std::array<double, 6>{h, h, 0, -h, h, 0});
  // 90 deg about x: R = [[1, 0, 0], [0, 0, -1], [0, 1, 0]].
  expect_all_near(rot6d(about_x(kPi / 2)), std::array<double, 6>{1, 0, 0, 0, 0, 1});
  expect_all_near(rot6d({1, 0, 0, 0}), std::array<double, 6>{1, 0, 0, 0, 1, 0});
  // Inverse: exact columns, and a predicted, non-orthonormal pair.
  expect_quat_near(quaternion_from_rot6d(rot6d(about_z(kPi / 4))), about_z(kPi / 4));
  expect_quat_near(quaternion_from_rot6d({2, 0, 0, 0.3, 5, 0}), {1, 0, 0, 0});
  EXPECT_THROW(quaternion_from_rot6d({1, 0, 0, 2, 0, 0}), ConfigError);
  const Quaternion odd = normalized({0.3, -0.5, 0.7, 0.1});
  expect_quat_near(quaternion_from_matrix(rotation_matrix(odd)), odd);
  expect_quat_near(quaternion_from_rot6d(rot6d(odd)), odd);
}

TEST(ExportResample, RelativePoseAndInterpolatedPose) {
  // First: at (1, 2, 3), turned 90 deg about z (its x axis is the world's y).
  const Pose first{{1, 2, 3}, about_z(kPi / 2)};
  // One metre along world y, same orientation: one metre along first's x.
  const Pose rel = relative_pose(first, Pose{{1, 3, 3}, about_z(kPi / 2)});
  expect_all_near(rel.position_m, Vec3{1, 0, 0});
  expect_quat_near(rel.orientation_wxyz, {1, 0, 0, 0});
  // Turned a further 90 deg: relative rotation is 90 deg about z.
  const Pose turned{{0, 2, 3}, about_z(kPi)};
  const Pose rel2 = relative_pose(first, turned);
  expect_all_near(rel2.position_m, Vec3{0, 1, 0});
  expect_quat_near(rel2.orientation_wxyz, about_z(kPi / 2));
  const Pose back = compose(first, rel2);
  expect_all_near(back.position_m, turned.position_m);
  expect_quat_near(back.orientation_wxyz, turned.orientation_wxyz);
  // The first pose relative to itself is the identity.
  const Pose self = relative_pose(first, first);
  expect_all_near(self.position_m, Vec3{0, 0, 0});
  expect_quat_near(self.orientation_wxyz, {1, 0, 0, 0});

  const std::vector<TimeNs> t{0, 100};
  const std::vector<Pose> poses{Pose{{0, 0, 0}, {1, 0, 0, 0}}, Pose{{2, -4, 6}, about_z(kPi / 2)}};
  const Pose mid = interpolate_pose(t, poses, 50);
  expect_all_near(mid.position_m, Vec3{1, -2, 3});
  expect_quat_near(mid.orientation_wxyz, about_z(kPi / 4));
  const Pose after = interpolate_pose(t, poses, 1000);
  expect_all_near(after.position_m, Vec3{2, -4, 6});
}

// --- image ----------------------------------------------------------------

TEST(ExportImage, AreaAverageAndChannelOrder) {
  // 4x2 BGR -> 2x1 RGB: each output pixel averages a 2x2 block.
  std::vector<std::uint8_t> bgr(4 * 2 * 3);
  for (std::size_t y = 0; y < 2; ++y)
    for (std::size_t x = 0; x < 4; ++x) {
      std::uint8_t* p = bgr.data() + (y * 4 + x) * 3;
      p[0] = static_cast<std::uint8_t>(10 * x);           // blue
      p[1] = static_cast<std::uint8_t>(100 + 10 * y);     // green
      p[2] = static_cast<std::uint8_t>(200 + x + 2 * y);  // red
    }
  std::vector<std::uint8_t> rgb;
  resize_to_rgb({bgr.data(), 4, 2, 0, PixelOrder::Bgr}, 2, 1, rgb);
  // Left block: x 0..1, y 0..1. red (200+201+202+203)/4 = 201.5 -> 202, green 105, blue 5.
  const std::vector<std::uint8_t> want{202, 105, 5, 204, 105, 25};
  EXPECT_EQ(rgb, want);
  // The same pixels declared RGB keep their order.
  resize_to_rgb({bgr.data(), 4, 2, 0, PixelOrder::Rgb}, 2, 1, rgb);
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{5, 105, 202, 25, 105, 204}));
  // Same size: a copy (with the swap). Padded rows: the stride is honoured.
  std::vector<std::uint8_t> padded(2 * 16, 0);
  for (std::size_t y = 0; y < 2; ++y)
    for (std::size_t i = 0; i < 12; ++i) padded[y * 16 + i] = bgr[y * 12 + i];
  resize_to_rgb({padded.data(), 4, 2, 16, PixelOrder::Rgb}, 4, 2, rgb);
  EXPECT_EQ(rgb, bgr);
  // Non-integer ratio of a flat image stays flat; growing interpolates.
  std::vector<std::uint8_t> flat(7 * 5 * 3, 77);
  resize_to_rgb({flat.data(), 7, 5, 0, PixelOrder::Bgr}, 3, 2, rgb);
  EXPECT_EQ(rgb, std::vector<std::uint8_t>(3 * 2 * 3, 77));
  const std::vector<std::uint8_t> two{0, 0, 0, 100, 100, 100};  // 2x1
  resize_to_rgb({two.data(), 2, 1, 0, PixelOrder::Rgb}, 4, 1, rgb);
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{0, 0, 0, 25, 25, 25, 75, 75, 75, 100, 100, 100}));
  EXPECT_THROW(resize_to_rgb({nullptr, 4, 2, 0, PixelOrder::Bgr}, 2, 2, rgb), ConfigError);
  EXPECT_THROW(resize_to_rgb({bgr.data(), 4, 2, 0, PixelOrder::Bgr}, 0, 2, rgb), ConfigError);
}

// Speed is a benchmark's business (machines here are shared): bench/, not a unit test.
TEST(ExportImage, FisheyeToPolicySizeKeepsAFlatImageFlat) {
  std::vector<std::uint8_t> bgr(800 * 800 * 3);
  for (std::size_t i = 0; i < bgr.size(); i += 3) {
    bgr[i] = 10;      // B
    bgr[i + 1] = 20;  // G
    bgr[i + 2] = 30;  // R
  }
  std::vector<std::uint8_t> rgb;
  resize_to_rgb({bgr.data(), 800, 800, 0, PixelOrder::Bgr}, 224, 224, rgb);
  ASSERT_EQ(rgb.size(), 224u * 224u * 3u);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    ASSERT_EQ(rgb[i], 30);
    ASSERT_EQ(rgb[i + 1], 20);
    ASSERT_EQ(rgb[i + 2], 10);
  }
}

// --- contract -------------------------------------------------------------

TEST(ExportContract, NamesAndWidths) {
  SampleOptions o;
  EXPECT_EQ(action_width(o), 26u);
  EXPECT_EQ(state_width(o), 20u);
  const auto a = action_names(o);
  ASSERT_EQ(a.size(), 26u);
  EXPECT_EQ(a[0], "wrist_x_m");
  EXPECT_EQ(a[2], "wrist_z_m");
  EXPECT_EQ(a[3], "wrist_rx_rad");
  EXPECT_EQ(a[5], "wrist_rz_rad");
  EXPECT_EQ(a[6], "thumb_cmc_flex_rad");
  EXPECT_EQ(a[10], "index_mcp_flex_rad");
  EXPECT_EQ(a[25], "little_dip_rad");
  const auto s = state_names(o);
  ASSERT_EQ(s.size(), 20u);
  EXPECT_EQ(s[4], "index_mcp_flex_rad");

  o.wrist_rotation = WristRotation::Rot6d;
  o.wrist_in_observation = WristInObservation::Included;
  EXPECT_EQ(action_width(o), 29u);
  EXPECT_EQ(state_width(o), 29u);
  const auto s6 = state_names(o);
  ASSERT_EQ(s6.size(), 29u);
  EXPECT_EQ(s6[20], "wrist_x_m");
  EXPECT_EQ(s6[23], "wrist_r00");
  EXPECT_EQ(s6[28], "wrist_r21");

  o.fps = 0;
  EXPECT_THROW(validate(o), ConfigError);
  o.fps = 30;
  o.image_width = 0;
  EXPECT_THROW(validate(o), ConfigError);
}

TEST(ExportContract, ObservationAndActionRoundTrip) {
  SampleOptions o;
  o.image_width = 2;
  o.image_height = 2;
  o.wrist_in_observation = WristInObservation::Included;
  const std::vector<std::uint8_t> bgr(4 * 4 * 3, 0);
  std::vector<std::uint8_t> frame = bgr;
  for (std::size_t i = 0; i < 16; ++i) frame[i * 3 + 2] = 200;  // pure red in BGR
  ObservationInputs in;
  for (std::size_t j = 0; j < kJointCount; ++j) in.encoders_rad[j] = 0.1 * double(j);
  const Pose first{{1, 2, 3}, about_z(kPi / 2)};
  in.wrist_pose = Pose{{1, 3, 3}, about_z(kPi)};
  in.frame = {frame.data(), 4, 4, 0, PixelOrder::Bgr};
  // Relative mode without the first pose is refused by name.
  EXPECT_THROW(build_observation(in, o), ConfigError);
  in.first_wrist_pose = first;
  const ObservationSample obs = build_observation(in, o);
  EXPECT_EQ(obs.image_width, 2);
  EXPECT_EQ(obs.image_height, 2);
  ASSERT_EQ(obs.image_rgb.size(), 12u);
  EXPECT_EQ(obs.image_rgb[0], 200);  // R first
  EXPECT_EQ(obs.image_rgb[1], 0);
  EXPECT_EQ(obs.image_rgb[2], 0);
  expect_all_near(obs.wrist_pose, std::vector<double>{1, 0, 0, 0, 0, kPi / 2});
  const auto state = obs.state();
  ASSERT_EQ(state.size(), 26u);
  EXPECT_DOUBLE_EQ(state[19], 1.9);
  EXPECT_NEAR(state[25], kPi / 2, 1e-12);

  for (WristRotation rot : {WristRotation::AxisAngle, WristRotation::Rot6d}) {
    for (WristFrame frame_kind : {WristFrame::Absolute, WristFrame::RelativeToFirst}) {
      o.wrist_rotation = rot;
      o.wrist_frame = frame_kind;
      ActionInputs ai;
      ai.wrist_pose = Pose{{0.5, -0.25, 0.125}, normalized({0.3, -0.5, 0.7, 0.1})};
      ai.first_wrist_pose = first;
      for (std::size_t j = 0; j < kJointCount; ++j) ai.hand_command_rad[j] = -0.05 * double(j);
      const ActionSample act = build_action(ai, o);
      ASSERT_EQ(act.values.size(), action_width(o));
      EXPECT_DOUBLE_EQ(act.values.back(), -0.95);
      const DecodedAction d = decode_action(act.values, first, o);
      expect_all_near(d.wrist_pose.position_m, ai.wrist_pose.position_m, 1e-12);
      expect_quat_near(d.wrist_pose.orientation_wxyz, ai.wrist_pose.orientation_wxyz, 1e-12);
      expect_all_near(d.hand_command_rad, ai.hand_command_rad);
    }
  }
  EXPECT_THROW(decode_action(std::vector<double>(5), first, o), ConfigError);
}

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
    p.orientation_wxyz = about_z(0.5 * secs(t));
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
