#pragma once
// Reduces a dense time series to what one pixel column can show: the first,
// minimum, maximum and last sample that fall into the column (the "M4"
// reduction). Never averages: an average hides the one-sample spike an
// operator must see. Pure C++, no Qt, so it is tested on its own.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace seedumi {

struct DecimatedColumn {
  std::uint32_t count = 0;  // samples in the column; 0: no data, the other fields are 0
  float first = 0.f;
  float min = 0.f;
  float max = 0.f;
  float last = 0.f;
  bool empty() const { return count == 0; }
};

// One channel of row-major samples: values[row * stride + channel] belongs to
// t_ns[row]. t_ns must be non-decreasing. The window [begin_ns, end_ns) is cut
// into column_count equal columns; samples outside it are ignored, and so are
// NaN values (a sensor fault must not poison the column's extremes). Returns
// exactly column_count columns (none when column_count is 0 or the window is
// empty or reversed). Throws std::invalid_argument when values is too short
// for t_ns.size() rows of `stride`, or when channel >= stride.
std::vector<DecimatedColumn> decimate_min_max(std::span<const std::int64_t> t_ns,
                                              std::span<const float> values, std::size_t stride,
                                              std::size_t channel, std::int64_t begin_ns,
                                              std::int64_t end_ns, std::size_t column_count);

// Every channel at once, one pass over the rows (several times faster than one
// call per channel on row-major data). Returns stride * column_count columns,
// channel-major: column c of channel k is at [k * column_count + c]; none when
// column_count is 0 or the window is empty or reversed. Same rules and the
// same std::invalid_argument as decimate_min_max.
std::vector<DecimatedColumn> decimate_min_max_all(std::span<const std::int64_t> t_ns,
                                                  std::span<const float> values, std::size_t stride,
                                                  std::int64_t begin_ns, std::int64_t end_ns,
                                                  std::size_t column_count);

// --- Columns aligned to fixed time buckets, kept between frames -------------
//
// Bucket b covers [b * bucket_ns, (b + 1) * bucket_ns): its edges are multiples
// of the bucket width, so a bucket, once out of reach of new samples, never
// changes. A live view showing the buckets [last - n + 1, last] then only has to
// fold in the rows that arrived and forget the buckets that left, instead of
// decimating the whole window every frame.

// floor(t_ns / bucket_ns), also for negative times. bucket_ns must be > 0.
std::int64_t bucket_of(std::int64_t t_ns, std::int64_t bucket_ns);

// The brute-force reference: every channel of the rows decimated into the
// buckets [first_bucket, first_bucket + column_count), channel-major like
// decimate_min_max_all. t_ns must be non-decreasing; NaN values are skipped.
// Throws std::invalid_argument for bucket_ns <= 0 and for values too short.
std::vector<DecimatedColumn> decimate_buckets(std::span<const std::int64_t> t_ns,
                                              std::span<const float> values, std::size_t stride,
                                              std::int64_t bucket_ns, std::int64_t first_bucket,
                                              std::size_t column_count);

// first/min/max/last of `channels` channels over the column_count buckets that
// end at lastBucket(), updated row by row. Rows may come in any order: first
// and last are decided by time stamps (equal stamps: first come, first), so
// the columns equal decimate_buckets() over the same rows sorted by time
// (stably), whatever order and batches they arrived in.
class BucketDecimator {
 public:
  BucketDecimator() = default;
  // Empty columns for the buckets [last_bucket - column_count + 1, last_bucket].
  // Throws std::invalid_argument for bucket_ns <= 0 or column_count == 0.
  void reset(std::size_t channels, std::size_t column_count, std::int64_t bucket_ns,
             std::int64_t last_bucket);
  // Slides the columns to end at last_bucket: the buckets that leave are
  // forgotten, the ones that enter start empty. Sliding back (a clock that
  // went back) empties every column: the rows must then be added again.
  void advanceTo(std::int64_t last_bucket);
  // Folds rows into the columns of their bucket; rows outside the shown
  // buckets are ignored, and so are NaN values. Channels beyond `stride` stay
  // empty, values beyond channels() are ignored. Same std::invalid_argument as
  // decimate_buckets when values is too short.
  void addRows(std::span<const std::int64_t> t_ns, std::span<const float> values,
               std::size_t stride);
  // Channel-major, oldest bucket first: column i of channel k is at
  // [k * columnCount() + i], like decimate_buckets(.., firstBucket(), columnCount()).
  void copyColumns(std::vector<DecimatedColumn>& out) const;

  std::size_t channels() const { return channels_; }
  std::size_t columnCount() const { return columns_; }
  std::int64_t bucketNs() const { return bucket_ns_; }
  std::int64_t lastBucket() const { return last_bucket_; }
  std::int64_t firstBucket() const {
    return last_bucket_ - static_cast<std::int64_t>(columns_) + 1;
  }

 private:
  // Ring slot of a shown bucket: buckets n apart share a slot, and no two shown ones do.
  std::size_t slotOf(std::int64_t bucket) const;
  void clearSlot(std::size_t slot);

  std::size_t channels_ = 0;
  std::size_t columns_ = 0;
  std::int64_t bucket_ns_ = 1;
  std::int64_t last_bucket_ = 0;
  // [channel * columns_ + slot]; the stamps decide first and last for late rows.
  std::vector<DecimatedColumn> ring_;
  std::vector<std::int64_t> first_t_ns_;
  std::vector<std::int64_t> last_t_ns_;
};

}  // namespace seedumi
