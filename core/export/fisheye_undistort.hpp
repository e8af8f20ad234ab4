#pragma once
// Optional undistortion of the policy image: the 150 degree fisheye frame
// re-projected to a pinhole view, through the rig camera's Kannala-Brandt
// (KB4, cv::fisheye) lens. A remap table built once per lens and size sends
// every output pixel to the fisheye point its ray hits; a frame then costs one
// bilinear lookup per output pixel. Plain C++ like the resize, so the exporter
// and the live policy client get the same pixels without OpenCV in core.
#include <array>
#include <cstdint>
#include <vector>

#include "core/export/image_resize.hpp"
#include "core/video/fisheye_lens.hpp"

namespace seedumi {

class FisheyeUndistorter {
 public:
  // A pinhole view of width x height px whose wider side spans fov_deg
  // (ConfigError: not in (0, lens fov) or beyond 170 degrees, where a pinhole
  // image degenerates). Output pixels whose ray lies outside the lens are black.
  FisheyeUndistorter(const FisheyeLens& lens, int width, int height, double fov_deg);

  // Re-projects `src` (the lens's size; ConfigError otherwise) into `out`,
  // tightly packed, in the source's channel order.
  void apply(const ImageView& src, std::vector<std::uint8_t>& out) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const FisheyeLens& lens() const { return lens_; }
  double fov_deg() const { return fov_deg_; }

 private:
  struct Tap {
    std::int32_t x0 = -1;  // top-left source pixel of the 2x2 neighbourhood; -1: black
    std::int32_t y0 = -1;
    float ax = 0, ay = 0;  // bilinear weights of the right / lower neighbours
  };
  FisheyeLens lens_;
  int width_ = 0;
  int height_ = 0;
  double fov_deg_ = 0;
  std::vector<Tap> taps_;  // row-major, one per output pixel
};

}  // namespace seedumi
