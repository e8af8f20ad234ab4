#include "core/export/fisheye_undistort.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr double kMaxPinholeFovDeg = 170.0;

double distorted_angle(const std::array<double, 4>& k, double theta_rad) {
  const double t2 = theta_rad * theta_rad;
  return theta_rad * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double radians(double deg) {
  return deg * std::numbers::pi / 180.0;
}

}  // namespace

FisheyeUndistorter::FisheyeUndistorter(const FisheyeLens& lens, int width, int height,
                                       double fov_deg)
    : lens_(lens), width_(width), height_(height), fov_deg_(fov_deg) {
  validate(lens);
  if (width <= 0 || height <= 0)
    throw ConfigError("undistort: output size " + std::to_string(width) + "x" +
                      std::to_string(height) + " is not positive");
  if (!(fov_deg > 0.0 && fov_deg < lens.fov_deg && fov_deg <= kMaxPinholeFovDeg))
    throw ConfigError("undistort: fov " + std::to_string(fov_deg) + " degrees is not in (0, " +
                      std::to_string(std::min(lens.fov_deg, kMaxPinholeFovDeg)) +
                      "): a pinhole view must be narrower than the lens (" +
                      std::to_string(lens.fov_deg) + ") and than 170 degrees");
  // One focal length for both axes (square pixels); the wider side spans the fov.
  const double f = 0.5 * std::max(width, height) / std::tan(radians(fov_deg) / 2.0);
  const double max_theta = radians(lens.fov_deg) / 2.0;
  taps_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      Tap& tap = taps_[static_cast<std::size_t>(v) * width + u];
      // The ray through the output pixel's centre, z = 1.
      const double x = (u + 0.5 - 0.5 * width) / f;
      const double y = (v + 0.5 - 0.5 * height) / f;
      const double r = std::hypot(x, y);
      const double theta = std::atan(r);
      if (theta > max_theta) continue;
      const double scale = r > 1e-12 ? distorted_angle(lens.k, theta) / r : 1.0;
      const double sx = lens.fx * scale * x + lens.cx;
      const double sy = lens.fy * scale * y + lens.cy;
      if (sx < 0.0 || sy < 0.0 || sx > lens.width - 1.0 || sy > lens.height - 1.0) continue;
      // The last column / row has no right / lower neighbour: step the pair back one.
      const int x0 = std::min(static_cast<int>(sx), lens.width - 2 < 0 ? 0 : lens.width - 2);
      const int y0 = std::min(static_cast<int>(sy), lens.height - 2 < 0 ? 0 : lens.height - 2);
      tap.x0 = x0;
      tap.y0 = y0;
      tap.ax = static_cast<float>(sx - x0);
      tap.ay = static_cast<float>(sy - y0);
    }
  }
}

void FisheyeUndistorter::apply(const ImageView& src, std::vector<std::uint8_t>& out) const {
  if (src.pixels == nullptr || src.width != lens_.width || src.height != lens_.height)
    throw ConfigError("undistort: the frame is " + std::to_string(src.width) + "x" +
                      std::to_string(src.height) + " but the lens describes " +
                      std::to_string(lens_.width) + "x" + std::to_string(lens_.height) +
                      " frames (wrong rig for these episodes?)");
  const std::size_t stride =
      src.row_stride_bytes == 0 ? static_cast<std::size_t>(src.width) * 3 : src.row_stride_bytes;
  // A 1-pixel-wide source has no right neighbour: read the same pixel twice.
  const std::size_t right = src.width > 1 ? 3 : 0;
  const std::size_t below = src.height > 1 ? stride : 0;
  out.resize(taps_.size() * 3);
  std::uint8_t* o = out.data();
  for (const Tap& tap : taps_) {
    if (tap.x0 < 0) {
      o[0] = o[1] = o[2] = 0;
    } else {
      const std::uint8_t* p = src.pixels + static_cast<std::size_t>(tap.y0) * stride +
                              static_cast<std::size_t>(tap.x0) * 3;
      for (std::size_t c = 0; c < 3; ++c) {
        const float top = p[c] + tap.ax * (static_cast<float>(p[c + right]) - p[c]);
        const float bottom =
            p[c + below] + tap.ax * (static_cast<float>(p[c + below + right]) - p[c + below]);
        o[c] = static_cast<std::uint8_t>(
            std::clamp(top + tap.ay * (bottom - top) + 0.5f, 0.0f, 255.0f));
      }
    }
    o += 3;
  }
}

}  // namespace seedumi
