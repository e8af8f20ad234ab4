#pragma once
// Normalisation statistics in the form LeRobot v3.0 keeps them (meta/stats.json
// and the stats/<feature>/<stat> columns of meta/episodes/*.parquet): per
// dimension min, max, mean, std (population, ddof 0), count, and the
// quantiles q01 q10 q50 q90 q99 (lerobot/datasets/compute_stats.py,
// DEFAULT_QUANTILES).
//
// Three accumulators, all with memory that does not grow with the data:
//  - RunningVectorStats: a whole dataset, fed one batch (an episode) at a time.
//    mean/std merge batches exactly (Chan et al.'s parallel Welford), min/max
//    are exact; quantiles are approximate, from a fixed-size histogram per
//    dimension that is re-binned when the range grows - the same scheme as
//    LeRobot's RunningQuantileStats (5000 bins), so the error is at most about
//    one bin width (range / 5000).
//  - exact_vector_stats(): one batch held in memory (one episode), quantiles
//    exact with numpy's default linear interpolation.
//  - PixelStats: uint8 image channels normalised to [0, 1]. A 256-bin count
//    per channel makes every statistic exact, quantiles included.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace seedumi::lerobot {

// The quantile levels and their stats keys, in LeRobot's order.
inline constexpr double kQuantileLevels[] = {0.01, 0.10, 0.50, 0.90, 0.99};
inline constexpr const char* kQuantileKeys[] = {"q01", "q10", "q50", "q90", "q99"};
inline constexpr std::size_t kQuantileCount = 5;

struct StatsSummary {
  std::vector<double> min, max, mean, std;
  std::vector<double> quantiles[kQuantileCount];  // one per kQuantileLevels entry
  std::int64_t count = 0;  // frames (vectors) or sampled images, as LeRobot counts
};

// Two summaries of one feature over disjoint frames (an existing dataset's meta/stats.json and
// the episodes appended to it), merged as LeRobot's aggregate_feature_stats does: count the sum,
// mean and std exact (count-weighted mean, parallel variance), min/max exact, each quantile the
// count-weighted mean of the two (an approximation: the values themselves are gone).
// ConfigError when the dimensions differ; a summary with count 0 is ignored.
StatsSummary merge_stats(const StatsSummary& a, const StatsSummary& b);

// Exact statistics of `rows` vectors of `dims` values stored row-major.
// ConfigError when rows == 0 or the size does not match.
StatsSummary exact_vector_stats(std::span<const double> values, std::size_t dims);

class RunningVectorStats {
 public:
  explicit RunningVectorStats(std::size_t dims, std::size_t histogram_bins = 5000);
  std::size_t dims() const { return dims_; }
  std::int64_t count() const { return count_; }
  // Adds `values.size() / dims` row-major vectors. NaN values are kept out of
  // the histogram (they would poison it) but count; their mean becomes NaN.
  void add_batch(std::span<const double> values);
  // ConfigError when nothing was added.
  StatsSummary summary() const;

 private:
  void rebin(std::size_t dim, double new_low, double new_high);
  std::size_t dims_;
  std::size_t bins_;
  std::int64_t count_ = 0;
  std::vector<double> mean_, m2_, min_, max_;
  std::vector<double> low_, high_;  // histogram edges per dimension
  std::vector<double> histogram_;   // dims * bins counts
};

class PixelStats {
 public:
  // RGB (3 channels interleaved, as the writer receives frames).
  explicit PixelStats(std::size_t channels = 3);
  // One image, rows tightly packed, `channels` interleaved uint8 values per
  // pixel. Like LeRobot (compute_stats.auto_downsample_height_width), an image
  // of 300 px or more is sampled every int(longer side / 150) pixels in both
  // directions; smaller ones whole.
  void add_image(std::span<const std::uint8_t> pixels, int width_px, int height_px);
  void merge(const PixelStats& other);
  std::int64_t images() const { return images_; }
  // Per channel, values in [0, 1]; count = images added.
  StatsSummary summary() const;
  void reset();

 private:
  std::size_t channels_;
  std::int64_t images_ = 0;
  std::vector<std::uint64_t> counts_;  // channels * 256
};

}  // namespace seedumi::lerobot
