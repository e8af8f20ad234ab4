#pragma once
// Policy-image resize in plain C++: area average when shrinking (every source
// pixel counts, no aliasing of the fisheye's fine detail), bilinear when
// growing, with BGR -> RGB on the way. Plain C++ rather than libswscale: the
// result does not depend on the FFmpeg version or its CPU-specific paths, and
// the exporter and the live policy client run this same code on the same
// frame, so they get the same pixels. FFmpeg also stays private to core/video.
// 800x800 -> 224x224 takes about 0.7 ms on the CI machine (vertical taps vectorised).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace seedumi {

enum class PixelOrder : std::uint8_t {
  Rgb = 1,
  Bgr,  // what the camera drivers and VideoReader deliver (OpenCV's layout)
};

// Borrowed 8-bit, 3-channel pixels; row_stride_bytes 0 means tightly packed (width * 3).
struct ImageView {
  const std::uint8_t* pixels = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride_bytes = 0;
  PixelOrder order = PixelOrder::Bgr;
};

// Resizes `src` to width x height RGB (row-major, channel last, tightly
// packed) into `rgb` (resized to fit; its capacity is reused between calls).
// The image is stretched to the target size, never cropped: the fisheye frames
// are square, as is the default 224 x 224. ConfigError for an empty or
// inconsistent source or a non-positive target size.
void resize_to_rgb(const ImageView& src, int width, int height, std::vector<std::uint8_t>& rgb);

}  // namespace seedumi
