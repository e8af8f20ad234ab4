// The optional pinhole undistortion of the policy image (core/export/fisheye_undistort): a
// fisheye frame synthesised through the sim camera's KB4 lens from a picture whose colour is a
// linear function of the pinhole coordinates must come back as that linear picture.
#include "core/export/fisheye_undistort.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "core/errors.hpp"
#include "core/export/sample_contract.hpp"

namespace seedumi {
namespace {

// The sim camera's lens (drivers/sim_camera sim_fisheye_intrinsics: 800x800, 150 degrees).
FisheyeLens sim_lens() {
  FisheyeLens lens;
  lens.width = 800;
  lens.height = 800;
  lens.fx = lens.fy = 308.0;
  lens.cx = lens.cy = 399.5;
  lens.k = {-0.00918, 0.04838, -0.04577, 0.00896};
  lens.fov_deg = 150.0;
  return lens;
}

double kb4(const FisheyeLens& l, double theta) {
  const double t2 = theta * theta;
  return theta * (1 + t2 * (l.k[0] + t2 * (l.k[1] + t2 * (l.k[2] + t2 * l.k[3]))));
}

// Colour as a function of the pinhole coordinates (x, y) = tan(theta) * direction.
std::uint8_t red_of(double x) {
  return static_cast<std::uint8_t>(std::lround(128.0 + 60.0 * x));
}
std::uint8_t green_of(double y) {
  return static_cast<std::uint8_t>(std::lround(128.0 + 60.0 * y));
}

// RGB fisheye frame: each pixel's ray (KB4 inverted by Newton), coloured by red_of / green_of.
std::vector<std::uint8_t> synthetic_fisheye(const FisheyeLens& l) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(l.width) * l.height * 3, 0);
  const double max_theta = l.fov_deg * std::numbers::pi / 360.0;
  for (int py = 0; py < l.height; ++py)
    for (int px = 0; px < l.width; ++px) {
      const double xd = (px - l.cx) / l.fx, yd = (py - l.cy) / l.fy;
      const double theta_d = std::hypot(xd, yd);
      double theta = theta_d;
      for (int i = 0; i < 20; ++i) {
        const double h = 1e-7;
        theta -= (kb4(l, theta) - theta_d) / ((kb4(l, theta + h) - kb4(l, theta - h)) / (2 * h));
      }
      if (theta > max_theta || theta > 1.45) continue;  // 83 degrees: tan stays in range
      const double s = theta_d > 1e-12 ? std::tan(theta) / theta_d : 1.0;
      std::uint8_t* p = rgb.data() + (static_cast<std::size_t>(py) * l.width + px) * 3;
      p[0] = red_of(s * xd);
      p[1] = green_of(s * yd);
      p[2] = 50;
    }
  return rgb;
}

TEST(FisheyeUndistort, StraightensTheSimLensIntoAPinholeView) {
  const FisheyeLens lens = sim_lens();
  const std::vector<std::uint8_t> fisheye = synthetic_fisheye(lens);
  const int size = 448;
  const double fov_deg = 120.0;
  FisheyeUndistorter undistort(lens, size, size, fov_deg);
  std::vector<std::uint8_t> out;
  undistort.apply({fisheye.data(), lens.width, lens.height, 0, PixelOrder::Rgb}, out);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(size) * size * 3);
  const double f = 0.5 * size / std::tan(fov_deg * std::numbers::pi / 360.0);
  int worst = 0;
  double total = 0;
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const std::uint8_t* p = out.data() + (static_cast<std::size_t>(v) * size + u) * 3;
      const double x = (u + 0.5 - 0.5 * size) / f, y = (v + 0.5 - 0.5 * size) / f;
      const int dr = std::abs(int(p[0]) - int(red_of(x)));
      const int dg = std::abs(int(p[1]) - int(green_of(y)));
      worst = std::max({worst, dr, dg});
      total += dr + dg;
      ASSERT_EQ(p[2], 50) << "pixel " << u << "," << v << " fell outside the lens";
    }
  // Straight lines come out straight: every pixel within the rounding of two bilinear steps.
  EXPECT_LE(worst, 2);
  EXPECT_LT(total / (2.0 * size * size), 0.5);
}

TEST(FisheyeUndistort, RaysBeyondTheLensAreBlackAndChannelsKeepTheirOrder) {
  FisheyeLens lens = sim_lens();
  std::vector<std::uint8_t> bgr(static_cast<std::size_t>(lens.width) * lens.height * 3);
  for (std::size_t i = 0; i < bgr.size(); i += 3) {
    bgr[i] = 10;
    bgr[i + 1] = 20;
    bgr[i + 2] = 30;
  }
  // 149 degrees across the side: the corners' rays (~160 degrees across) miss the 150 lens.
  FisheyeUndistorter wide(lens, 64, 64, 149.0);
  std::vector<std::uint8_t> out;
  wide.apply({bgr.data(), lens.width, lens.height, 0, PixelOrder::Bgr}, out);
  EXPECT_EQ(out[0], 0);  // a corner
  const std::size_t centre = (32 * 64 + 32) * 3;
  EXPECT_EQ(out[centre], 10);  // BGR in, BGR out
  EXPECT_EQ(out[centre + 2], 30);
}

TEST(FisheyeUndistort, BadLensesFramesAndViewsAreRefusedByName) {
  FisheyeLens lens = sim_lens();
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      message([&] { FisheyeUndistorter(lens, 64, 64, 150.0); }).find("narrower than the lens"),
      std::string::npos);
  EXPECT_NE(message([&] { FisheyeUndistorter(lens, 0, 64, 90.0); }).find("output size"),
            std::string::npos);
  FisheyeLens folded = lens;
  folded.k = {-0.5, 0, 0, 0};
  EXPECT_NE(message([&] { FisheyeUndistorter(folded, 64, 64, 90.0); }).find("folds back"),
            std::string::npos);
  FisheyeLens flat = lens;
  flat.fx = 0;
  EXPECT_NE(message([&] { validate(flat); }).find("focal length"), std::string::npos);
  FisheyeUndistorter ok(lens, 64, 64, 90.0);
  std::vector<std::uint8_t> small(400 * 400 * 3), out;
  EXPECT_NE(message([&] {
              ok.apply({small.data(), 400, 400, 0, PixelOrder::Bgr}, out);
            }).find("400x400 but the lens describes 800x800"),
            std::string::npos);
  // Through the sample options: validate() refuses the same lens.
  SampleOptions o;
  o.projection = ImageProjection::Pinhole;
  o.lens = folded;
  EXPECT_NE(message([&] { validate(o); }).find("folds back"), std::string::npos);
}

TEST(FisheyeUndistort, TheObservationBuilderUndistortsThenResizes) {
  const FisheyeLens lens = sim_lens();
  const std::vector<std::uint8_t> fisheye = synthetic_fisheye(lens);
  SampleOptions o;
  o.projection = ImageProjection::Pinhole;
  o.lens = lens;
  o.pinhole_fov_deg = 120.0;
  ObservationBuilder builder(o);
  ObservationInputs in;
  in.frame = {fisheye.data(), lens.width, lens.height, 0, PixelOrder::Rgb};
  ObservationSample obs;
  builder.build(in, obs);
  ASSERT_EQ(obs.image_rgb.size(), 224u * 224u * 3u);
  const double f = 0.5 * 224 / std::tan(120.0 * std::numbers::pi / 360.0);
  // The centre column's red is 128 (x = 0 up to half a pixel), the left edge's far lower.
  const std::uint8_t* mid = obs.image_rgb.data() + (112 * 224 + 112) * 3;
  EXPECT_NEAR(mid[0], red_of(0.5 / f), 2);
  const std::uint8_t* left = obs.image_rgb.data() + (112 * 224 + 0) * 3;
  EXPECT_NEAR(left[0], red_of((0.5 - 112) / f), 2);
  // The same as the one-off builder.
  EXPECT_EQ(build_observation(in, o).image_rgb, obs.image_rgb);
}

}  // namespace
}  // namespace seedumi
