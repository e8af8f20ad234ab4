#include "core/export/feature_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"

namespace seedumi::lerobot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// numpy.quantile's default ("linear"): between the order statistics around (n - 1) * q.
double linear_quantile(const std::vector<double>& sorted, double q) {
  const double position = static_cast<double>(sorted.size() - 1) * q;
  const auto lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(lower + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(lower);
  return sorted[lower] + fraction * (sorted[upper] - sorted[lower]);
}

StatsSummary empty_summary(std::size_t dims) {
  StatsSummary s;
  s.min.assign(dims, kNaN);
  s.max.assign(dims, kNaN);
  s.mean.assign(dims, kNaN);
  s.std.assign(dims, kNaN);
  for (auto& q : s.quantiles) q.assign(dims, kNaN);
  return s;
}

}  // namespace

StatsSummary exact_vector_stats(std::span<const double> values, std::size_t dims) {
  if (dims == 0 || values.empty() || values.size() % dims != 0) {
    throw ConfigError("statistics need at least one vector of " + std::to_string(dims) +
                      " values, got " + std::to_string(values.size()) + " values");
  }
  const std::size_t rows = values.size() / dims;
  StatsSummary s = empty_summary(dims);
  s.count = static_cast<std::int64_t>(rows);
  std::vector<double> column(rows);
  for (std::size_t d = 0; d < dims; ++d) {
    double sum = 0.0;
    for (std::size_t r = 0; r < rows; ++r) {
      column[r] = values[r * dims + d];
      sum += column[r];
    }
    const double mean = sum / static_cast<double>(rows);
    double m2 = 0.0;  // two passes: no cancellation for values far from zero
    for (double v : column) m2 += (v - mean) * (v - mean);
    s.mean[d] = mean;
    s.std[d] = std::sqrt(m2 / static_cast<double>(rows));
    if (std::isnan(mean)) continue;  // NaN inside: order statistics are meaningless
    std::sort(column.begin(), column.end());
    s.min[d] = column.front();
    s.max[d] = column.back();
    for (std::size_t q = 0; q < kQuantileCount; ++q) {
      s.quantiles[q][d] = linear_quantile(column, kQuantileLevels[q]);
    }
  }
  return s;
}

StatsSummary merge_stats(const StatsSummary& a, const StatsSummary& b) {
  const std::size_t dims = a.mean.size();
  const auto same = [dims](const std::vector<double>& v) { return v.size() == dims; };
  bool ok = b.mean.size() == dims && same(a.min) && same(a.max) && same(a.std) && same(b.min) &&
            same(b.max) && same(b.std);
  for (std::size_t q = 0; q < kQuantileCount; ++q)
    ok = ok && same(a.quantiles[q]) && same(b.quantiles[q]);
  if (!ok)
    throw ConfigError("statistics of " + std::to_string(dims) + " and " +
                      std::to_string(b.mean.size()) + " dimensions cannot be merged");
  if (b.count <= 0) return a;
  if (a.count <= 0) return b;
  StatsSummary s = empty_summary(dims);
  s.count = a.count + b.count;
  const double n_a = static_cast<double>(a.count);
  const double n_b = static_cast<double>(b.count);
  const double n = n_a + n_b;
  for (std::size_t d = 0; d < dims; ++d) {
    s.mean[d] = (a.mean[d] * n_a + b.mean[d] * n_b) / n;
    const double da = a.mean[d] - s.mean[d];
    const double db = b.mean[d] - s.mean[d];
    const double var =
        ((a.std[d] * a.std[d] + da * da) * n_a + (b.std[d] * b.std[d] + db * db) * n_b) / n;
    s.std[d] = std::sqrt(std::max(0.0, var));
    s.min[d] = std::fmin(a.min[d], b.min[d]);  // NaN (no finite value) on one side is ignored
    s.max[d] = std::fmax(a.max[d], b.max[d]);
    for (std::size_t q = 0; q < kQuantileCount; ++q) {
      const double qa = a.quantiles[q][d];
      const double qb = b.quantiles[q][d];
      s.quantiles[q][d] = std::isnan(qa) ? qb : std::isnan(qb) ? qa : (qa * n_a + qb * n_b) / n;
    }
  }
  return s;
}

RunningVectorStats::RunningVectorStats(std::size_t dims, std::size_t histogram_bins)
    : dims_(dims),
      bins_(histogram_bins),
      mean_(dims, 0.0),
      m2_(dims, 0.0),
      min_(dims, kInf),
      max_(dims, -kInf),
      low_(dims, 0.0),
      high_(dims, 0.0),
      histogram_(dims * histogram_bins, 0.0) {
  if (dims == 0 || histogram_bins < 2) {
    throw ConfigError("running statistics need dims >= 1 and at least 2 histogram bins");
  }
}

void RunningVectorStats::rebin(std::size_t dim, double new_low, double new_high) {
  // Every old bin's count moves to the new bin holding its centre (what LeRobot's
  // _adjust_histograms does): the error stays within about one bin width.
  std::vector<double> old(histogram_.begin() + static_cast<std::ptrdiff_t>(dim * bins_),
                          histogram_.begin() + static_cast<std::ptrdiff_t>((dim + 1) * bins_));
  double* bins = histogram_.data() + dim * bins_;
  std::fill(bins, bins + bins_, 0.0);
  const double old_width = (high_[dim] - low_[dim]) / static_cast<double>(bins_);
  const double new_width = (new_high - new_low) / static_cast<double>(bins_);
  for (std::size_t b = 0; b < bins_; ++b) {
    if (old[b] == 0.0) continue;
    const double centre = low_[dim] + (static_cast<double>(b) + 0.5) * old_width;
    std::size_t target = 0;
    if (new_width > 0.0) {
      const double index = std::floor((centre - new_low) / new_width);
      target = static_cast<std::size_t>(std::clamp(index, 0.0, static_cast<double>(bins_ - 1)));
    }
    bins[target] += old[b];
  }
  low_[dim] = new_low;
  high_[dim] = new_high;
}

void RunningVectorStats::add_batch(std::span<const double> values) {
  if (values.size() % dims_ != 0) {
    throw ConfigError("statistics batch of " + std::to_string(values.size()) +
                      " values is not a whole number of " + std::to_string(dims_) +
                      "-value vectors");
  }
  const std::size_t rows = values.size() / dims_;
  if (rows == 0) return;
  const bool first = count_ == 0;
  const double n_a = static_cast<double>(count_);
  const double n_b = static_cast<double>(rows);
  const double n = n_a + n_b;
  for (std::size_t d = 0; d < dims_; ++d) {
    double sum = 0.0, batch_min = kInf, batch_max = -kInf;
    for (std::size_t r = 0; r < rows; ++r) {
      const double v = values[r * dims_ + d];
      sum += v;
      if (v < batch_min) batch_min = v;
      if (v > batch_max) batch_max = v;
    }
    const double batch_mean = sum / n_b;
    double batch_m2 = 0.0;
    for (std::size_t r = 0; r < rows; ++r) {
      const double delta = values[r * dims_ + d] - batch_mean;
      batch_m2 += delta * delta;
    }
    // Chan et al.: merge (count, mean, M2) of the batch into the running ones.
    const double delta = batch_mean - mean_[d];
    mean_[d] += delta * n_b / n;
    m2_[d] += batch_m2 + delta * delta * n_a * n_b / n;

    if (batch_min > batch_max) continue;  // only NaN in this batch
    if (first || min_[d] > max_[d]) {
      low_[d] = batch_min;
      high_[d] = batch_max;
    } else if (batch_min < low_[d] || batch_max > high_[d]) {
      rebin(d, std::min(low_[d], batch_min), std::max(high_[d], batch_max));
    }
    min_[d] = std::min(min_[d], batch_min);
    max_[d] = std::max(max_[d], batch_max);
    double* bins = histogram_.data() + d * bins_;
    const double width = (high_[d] - low_[d]) / static_cast<double>(bins_);
    for (std::size_t r = 0; r < rows; ++r) {
      const double v = values[r * dims_ + d];
      if (std::isnan(v)) continue;
      std::size_t b = 0;
      if (width > 0.0) {
        const double index = std::floor((v - low_[d]) / width);
        b = static_cast<std::size_t>(std::clamp(index, 0.0, static_cast<double>(bins_ - 1)));
      }
      bins[b] += 1.0;
    }
  }
  count_ += static_cast<std::int64_t>(rows);
}

StatsSummary RunningVectorStats::summary() const {
  if (count_ == 0) throw ConfigError("no values were added to the statistics");
  StatsSummary s = empty_summary(dims_);
  s.count = count_;
  for (std::size_t d = 0; d < dims_; ++d) {
    s.mean[d] = mean_[d];
    s.std[d] = std::sqrt(std::max(0.0, m2_[d] / static_cast<double>(count_)));
    if (min_[d] > max_[d]) continue;
    s.min[d] = min_[d];
    s.max[d] = max_[d];
    const double* bins = histogram_.data() + d * bins_;
    double total = 0.0;
    for (std::size_t b = 0; b < bins_; ++b) total += bins[b];
    const double width = (high_[d] - low_[d]) / static_cast<double>(bins_);
    for (std::size_t q = 0; q < kQuantileCount; ++q) {
      // Linear interpolation inside the bin where the cumulative count reaches q * total.
      const double target = kQuantileLevels[q] * total;
      double before = 0.0;
      double value = max_[d];
      for (std::size_t b = 0; b < bins_; ++b) {
        if (before + bins[b] >= target && bins[b] > 0.0) {
          const double fraction = (target - before) / bins[b];
          value = low_[d] + (static_cast<double>(b) + fraction) * width;
          break;
        }
        before += bins[b];
      }
      s.quantiles[q][d] = std::clamp(value, min_[d], max_[d]);
    }
  }
  return s;
}

PixelStats::PixelStats(std::size_t channels) : channels_(channels), counts_(channels * 256, 0) {
  if (channels == 0) throw ConfigError("pixel statistics need at least one channel");
}

void PixelStats::add_image(std::span<const std::uint8_t> pixels, int width_px, int height_px) {
  const auto width = static_cast<std::size_t>(std::max(width_px, 0));
  const auto height = static_cast<std::size_t>(std::max(height_px, 0));
  if (width == 0 || height == 0 || pixels.size() != width * height * channels_) {
    throw ConfigError("image of " + std::to_string(pixels.size()) + " bytes is not " +
                      std::to_string(width_px) + "x" + std::to_string(height_px) + "x" +
                      std::to_string(channels_));
  }
  const std::size_t longer = std::max(width, height);
  const std::size_t step =
      longer < 300 ? 1 : std::max<std::size_t>(1, (width > height ? width : height) / 150);
  for (std::size_t y = 0; y < height; y += step) {
    const std::uint8_t* row = pixels.data() + y * width * channels_;
    for (std::size_t x = 0; x < width; x += step) {
      for (std::size_t c = 0; c < channels_; ++c) ++counts_[c * 256 + row[x * channels_ + c]];
    }
  }
  ++images_;
}

void PixelStats::merge(const PixelStats& other) {
  if (other.channels_ != channels_)
    throw ConfigError("pixel statistics of different channel counts");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  images_ += other.images_;
}

void PixelStats::reset() {
  std::fill(counts_.begin(), counts_.end(), 0);
  images_ = 0;
}

StatsSummary PixelStats::summary() const {
  if (images_ == 0) throw ConfigError("no images were added to the pixel statistics");
  StatsSummary s = empty_summary(channels_);
  s.count = images_;
  for (std::size_t c = 0; c < channels_; ++c) {
    const std::uint64_t* counts = counts_.data() + c * 256;
    std::uint64_t total = 0;
    double sum = 0.0;
    for (std::size_t v = 0; v < 256; ++v) {
      total += counts[v];
      sum += static_cast<double>(counts[v]) * static_cast<double>(v);
    }
    if (total == 0) continue;
    const double mean = sum / static_cast<double>(total);
    double m2 = 0.0;
    std::size_t lowest = 255, highest = 0;
    for (std::size_t v = 0; v < 256; ++v) {
      if (counts[v] == 0) continue;
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
      const double delta = static_cast<double>(v) - mean;
      m2 += static_cast<double>(counts[v]) * delta * delta;
    }
    // The value of the rank-th smallest pixel (0-based).
    auto value_at = [&](std::uint64_t rank) {
      std::uint64_t seen = 0;
      for (std::size_t v = 0; v < 256; ++v) {
        seen += counts[v];
        if (seen > rank) return static_cast<double>(v);
      }
      return static_cast<double>(highest);
    };
    s.mean[c] = mean / 255.0;
    s.std[c] = std::sqrt(m2 / static_cast<double>(total)) / 255.0;
    s.min[c] = static_cast<double>(lowest) / 255.0;
    s.max[c] = static_cast<double>(highest) / 255.0;
    for (std::size_t q = 0; q < kQuantileCount; ++q) {
      const double position = static_cast<double>(total - 1) * kQuantileLevels[q];
      const auto lower = static_cast<std::uint64_t>(std::floor(position));
      const double fraction = position - static_cast<double>(lower);
      const double a = value_at(lower);
      const double b = lower + 1 < total ? value_at(lower + 1) : a;
      s.quantiles[q][c] = (a + fraction * (b - a)) / 255.0;
    }
  }
  return s;
}

}  // namespace seedumi::lerobot
