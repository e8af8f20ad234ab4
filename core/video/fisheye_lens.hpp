#pragma once
// The fisheye camera's lens as plain numbers: what the studio's fisheye view,
// the exporter's undistortion and a live policy client all read it as.
#include <array>

namespace seedumi {

// The camera's intrinsics as the rig file (or the sim camera) gives them; the
// same fields as cv::fisheye: theta_d = theta (1 + k1 t^2 + k2 t^4 + k3 t^6 + k4 t^8).
struct FisheyeLens {
  int width = 0;  // px, the size of the frames the lens describes
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px; (0, 0) is the top-left pixel's centre
  std::array<double, 4> k{};
  double fov_deg = 0;  // the lens's full field of view
};

// ConfigError naming the field: non-positive size or focal length, a field of
// view outside (0, 180) or a polynomial that folds back inside it.
void validate(const FisheyeLens& lens);

}  // namespace seedumi
