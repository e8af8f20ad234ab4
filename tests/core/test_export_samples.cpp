// The sample contract and the resampling under it: hand-computed values for
// the math (interpolation, hold, slerp, rotation representations, relative
// poses, resize) and the contract's names, widths and round trip. The
// episode sampler over written episodes: test_episode_sampler.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/export/image_resize.hpp"
#include "core/export/resample.hpp"
#include "core/export/sample_contract.hpp"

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

}  // namespace
