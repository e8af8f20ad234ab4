#include "core/export/image_resize.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

// Output sample i of one axis is sum(weight * src[first + t]) over its taps.
struct Taps {
  std::vector<std::size_t> first;   // per output sample
  std::vector<std::size_t> count;   // per output sample
  std::vector<std::size_t> offset;  // per output sample, into weights
  std::vector<float> weights;
};

// Shrinking: output i covers source [i * s, (i + 1) * s), s = src / dst; each
// source pixel weighs its overlap. Growing: bilinear between pixel centres.
Taps make_taps(int src_size, int dst_size) {
  Taps taps;
  const auto n = static_cast<std::size_t>(dst_size);
  taps.first.resize(n);
  taps.count.resize(n);
  taps.offset.resize(n);
  const double scale = static_cast<double>(src_size) / static_cast<double>(dst_size);
  for (std::size_t i = 0; i < n; ++i) {
    taps.offset[i] = taps.weights.size();
    if (scale >= 1.0) {
      const double lo = static_cast<double>(i) * scale;
      const double hi = lo + scale;
      const auto j0 = static_cast<std::size_t>(std::floor(lo));
      const auto j1 =
          std::min(static_cast<std::size_t>(std::ceil(hi)), static_cast<std::size_t>(src_size));
      taps.first[i] = j0;
      for (std::size_t j = j0; j < j1; ++j) {
        const double overlap =
            std::min(hi, static_cast<double>(j + 1)) - std::max(lo, static_cast<double>(j));
        taps.weights.push_back(static_cast<float>(std::max(overlap, 0.0) / scale));
      }
      taps.count[i] = j1 - j0;
    } else {
      const double x = std::clamp((static_cast<double>(i) + 0.5) * scale - 0.5, 0.0,
                                  static_cast<double>(src_size - 1));
      const auto j0 = static_cast<std::size_t>(std::floor(x));
      const double a = x - static_cast<double>(j0);
      taps.first[i] = j0;
      if (j0 + 1 < static_cast<std::size_t>(src_size) && a > 0.0) {
        taps.weights.push_back(static_cast<float>(1.0 - a));
        taps.weights.push_back(static_cast<float>(a));
        taps.count[i] = 2;
      } else {
        taps.weights.push_back(1.0f);
        taps.count[i] = 1;
      }
    }
  }
  return taps;
}

}  // namespace

void resize_to_rgb(const ImageView& src, int width, int height, std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0)
    throw ConfigError("image resize: target size " + std::to_string(width) + "x" +
                      std::to_string(height) + " is not positive");
  if (src.pixels == nullptr || src.width <= 0 || src.height <= 0)
    throw ConfigError("image resize: the source image is empty (" + std::to_string(src.width) +
                      "x" + std::to_string(src.height) + ")");
  const std::size_t src_w = static_cast<std::size_t>(src.width);
  const std::size_t src_h = static_cast<std::size_t>(src.height);
  const std::size_t stride = src.row_stride_bytes == 0 ? src_w * 3 : src.row_stride_bytes;
  if (stride < src_w * 3)
    throw ConfigError("image resize: row stride " + std::to_string(stride) + " is below " +
                      std::to_string(src_w * 3) + " bytes");
  const std::size_t dst_w = static_cast<std::size_t>(width);
  const std::size_t dst_h = static_cast<std::size_t>(height);
  const Taps tx = make_taps(src.width, width);
  const Taps ty = make_taps(src.height, height);
  // Channel c of the output reads source channel map[c].
  const std::size_t map[3] = {src.order == PixelOrder::Bgr ? 2u : 0u, 1u,
                              src.order == PixelOrder::Bgr ? 0u : 2u};

  // Vertical pass first, one output row at a time: the taps run over whole
  // source rows (contiguous bytes, which the compiler vectorises) into one
  // row-sized accumulator, then the horizontal taps run over that row only.
  // Horizontal-first over every source row cost twice as much (profiled in
  // bench_export) and needed a src_h x dst_w float buffer per frame.
  const std::size_t row_values = src_w * 3;
  std::vector<float> column(row_values);
  rgb.resize(dst_w * dst_h * 3);
  for (std::size_t y = 0; y < dst_h; ++y) {
    std::fill(column.begin(), column.end(), 0.0f);
    const float* wy = ty.weights.data() + ty.offset[y];
    for (std::size_t t = 0; t < ty.count[y]; ++t) {
      const std::uint8_t* in = src.pixels + (ty.first[y] + t) * stride;
      const float w = wy[t];
      float* acc = column.data();
      for (std::size_t i = 0; i < row_values; ++i) acc[i] += w * static_cast<float>(in[i]);
    }
    std::uint8_t* out = rgb.data() + y * dst_w * 3;
    for (std::size_t x = 0; x < dst_w; ++x) {
      float acc[3] = {0.0f, 0.0f, 0.0f};
      const float* p = column.data() + tx.first[x] * 3;
      const float* wx = tx.weights.data() + tx.offset[x];
      for (std::size_t t = 0; t < tx.count[x]; ++t, p += 3) {
        acc[0] += wx[t] * p[0];
        acc[1] += wx[t] * p[1];
        acc[2] += wx[t] * p[2];
      }
      for (std::size_t c = 0; c < 3; ++c)
        out[x * 3 + c] = static_cast<std::uint8_t>(std::clamp(acc[map[c]] + 0.5f, 0.0f, 255.0f));
    }
  }
}

}  // namespace seedumi
