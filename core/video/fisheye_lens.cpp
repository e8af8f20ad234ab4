#include "core/video/fisheye_lens.hpp"

#include <numbers>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

double distorted_angle(const std::array<double, 4>& k, double theta_rad) {
  const double t2 = theta_rad * theta_rad;
  return theta_rad * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

}  // namespace

void validate(const FisheyeLens& lens) {
  if (lens.width <= 0 || lens.height <= 0)
    throw ConfigError("fisheye lens: size " + std::to_string(lens.width) + "x" +
                      std::to_string(lens.height) + " is not positive");
  if (!(lens.fx > 0.0) || !(lens.fy > 0.0))
    throw ConfigError("fisheye lens: focal length fx " + std::to_string(lens.fx) + ", fy " +
                      std::to_string(lens.fy) + " is not positive");
  if (!(lens.fov_deg > 0.0 && lens.fov_deg < 180.0))
    throw ConfigError("fisheye lens: fov_deg " + std::to_string(lens.fov_deg) +
                      " is not in (0, 180)");
  // theta_d must grow with theta over the whole field, or two rays land on one pixel.
  const double half = lens.fov_deg * std::numbers::pi / 180.0 / 2.0;
  double previous = 0.0;
  for (int i = 1; i <= 200; ++i) {
    const double d = distorted_angle(lens.k, half * i / 200.0);
    if (!(d > previous))
      throw ConfigError(
          "fisheye lens: the distortion polynomial k folds back inside the field "
          "of view (at " +
          std::to_string(lens.fov_deg * i / 400.0) + " degrees off axis)");
    previous = d;
  }
}

}  // namespace seedumi
