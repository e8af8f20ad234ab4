#include "widgets/trace_decimation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace seedumi {
namespace {

void check_shape(std::size_t rows, std::size_t values, std::size_t stride) {
  if (stride == 0 || values < rows * stride) {
    throw std::invalid_argument("decimate_min_max: " + std::to_string(values) +
                                " values cannot hold " + std::to_string(rows) + " rows of " +
                                std::to_string(stride));
  }
}

inline void add(DecimatedColumn& col, float v) {
  if (std::isnan(v)) return;
  if (col.count == 0) {
    col.first = col.min = col.max = v;
  } else {
    col.min = std::min(col.min, v);
    col.max = std::max(col.max, v);
  }
  col.last = v;
  ++col.count;
}

// Channels [first, first + count) into out[(ch - first) * n + column]. Sample at
// offset o belongs to column floor(o * n / span); rather than divide per sample,
// walk the columns: column c starts at offset ceil(c * span / n). Exact in 64-bit
// integers unless span * n overflows (windows of weeks), then long double.
// Rows are read once, in memory order, for all channels: row-major input stays
// in cache, which matters more than anything else here.
void decimate_into(std::span<const std::int64_t> t_ns, std::span<const float> values,
                   std::size_t stride, std::size_t first, std::size_t count, std::int64_t begin_ns,
                   std::int64_t end_ns, std::size_t n, std::vector<DecimatedColumn>& out) {
  out.assign(count * n, DecimatedColumn{});
  const auto span = static_cast<std::uint64_t>(end_ns - begin_ns);
  const bool exact = span <= std::numeric_limits<std::uint64_t>::max() / n;
  const auto column_start_ns = [&](std::uint64_t c) -> std::int64_t {
    if (c >= n) return end_ns;
    const std::uint64_t offset =
        exact ? (c * span + n - 1) / n
              : static_cast<std::uint64_t>(
                    std::ceil(static_cast<long double>(c) * static_cast<long double>(span) /
                              static_cast<long double>(n)));
    return begin_ns + static_cast<std::int64_t>(offset);
  };
  std::size_t row =
      static_cast<std::size_t>(std::lower_bound(t_ns.begin(), t_ns.end(), begin_ns) - t_ns.begin());
  for (std::size_t c = 0; c < n && row < t_ns.size(); ++c) {
    const std::int64_t next_start = column_start_ns(c + 1);
    for (; row < t_ns.size() && t_ns[row] < next_start; ++row) {
      const float* v = values.data() + row * stride + first;
      for (std::size_t ch = 0; ch < count; ++ch) add(out[ch * n + c], v[ch]);
    }
  }
}

}  // namespace

std::vector<DecimatedColumn> decimate_min_max(std::span<const std::int64_t> t_ns,
                                              std::span<const float> values, std::size_t stride,
                                              std::size_t channel, std::int64_t begin_ns,
                                              std::int64_t end_ns, std::size_t column_count) {
  if (channel >= stride) {
    throw std::invalid_argument("decimate_min_max: channel " + std::to_string(channel) +
                                " is outside rows of " + std::to_string(stride) + " values");
  }
  check_shape(t_ns.size(), values.size(), stride);
  std::vector<DecimatedColumn> out;
  if (column_count == 0 || end_ns <= begin_ns) return out;
  decimate_into(t_ns, values, stride, channel, 1, begin_ns, end_ns, column_count, out);
  return out;
}

std::vector<DecimatedColumn> decimate_min_max_all(std::span<const std::int64_t> t_ns,
                                                  std::span<const float> values, std::size_t stride,
                                                  std::int64_t begin_ns, std::int64_t end_ns,
                                                  std::size_t column_count) {
  check_shape(t_ns.size(), values.size(), stride);
  std::vector<DecimatedColumn> out;
  if (column_count == 0 || end_ns <= begin_ns) return out;
  decimate_into(t_ns, values, stride, 0, stride, begin_ns, end_ns, column_count, out);
  return out;
}

std::int64_t bucket_of(std::int64_t t_ns, std::int64_t bucket_ns) {
  const std::int64_t q = t_ns / bucket_ns;
  return (t_ns % bucket_ns != 0 && t_ns < 0) ? q - 1 : q;
}

std::vector<DecimatedColumn> decimate_buckets(std::span<const std::int64_t> t_ns,
                                              std::span<const float> values, std::size_t stride,
                                              std::int64_t bucket_ns, std::int64_t first_bucket,
                                              std::size_t column_count) {
  if (bucket_ns <= 0) {
    throw std::invalid_argument("decimate_buckets: bucket width " + std::to_string(bucket_ns) +
                                " ns is not positive");
  }
  check_shape(t_ns.size(), values.size(), stride);
  // Deliberately the plain loop, sample by sample: the reference the
  // incremental columns are checked against.
  std::vector<DecimatedColumn> out(stride * column_count);
  for (std::size_t row = 0; row < t_ns.size(); ++row) {
    const std::int64_t offset = bucket_of(t_ns[row], bucket_ns) - first_bucket;
    if (offset < 0 || offset >= static_cast<std::int64_t>(column_count)) continue;
    for (std::size_t ch = 0; ch < stride; ++ch) {
      add(out[ch * column_count + static_cast<std::size_t>(offset)], values[row * stride + ch]);
    }
  }
  return out;
}

void BucketDecimator::reset(std::size_t channels, std::size_t column_count, std::int64_t bucket_ns,
                            std::int64_t last_bucket) {
  if (bucket_ns <= 0 || column_count == 0) {
    throw std::invalid_argument("BucketDecimator::reset: " + std::to_string(column_count) +
                                " columns of " + std::to_string(bucket_ns) +
                                " ns (both must be positive)");
  }
  channels_ = channels;
  columns_ = column_count;
  bucket_ns_ = bucket_ns;
  last_bucket_ = last_bucket;
  ring_.assign(channels * column_count, DecimatedColumn{});
  first_t_ns_.assign(ring_.size(), 0);
  last_t_ns_.assign(ring_.size(), 0);
}

std::size_t BucketDecimator::slotOf(std::int64_t bucket) const {
  const auto n = static_cast<std::int64_t>(columns_);
  return static_cast<std::size_t>(((bucket % n) + n) % n);
}

void BucketDecimator::clearSlot(std::size_t slot) {
  for (std::size_t ch = 0; ch < channels_; ++ch) ring_[ch * columns_ + slot] = DecimatedColumn{};
}

void BucketDecimator::advanceTo(std::int64_t last_bucket) {
  if (columns_ == 0 || last_bucket == last_bucket_) return;
  const bool all_leave = last_bucket < last_bucket_ ||
                         last_bucket - last_bucket_ >= static_cast<std::int64_t>(columns_);
  if (all_leave) {
    std::fill(ring_.begin(), ring_.end(), DecimatedColumn{});
  } else {
    for (std::int64_t b = last_bucket_ + 1; b <= last_bucket; ++b) clearSlot(slotOf(b));
  }
  last_bucket_ = last_bucket;
}

void BucketDecimator::addRows(std::span<const std::int64_t> t_ns, std::span<const float> values,
                              std::size_t stride) {
  check_shape(t_ns.size(), values.size(), stride);
  if (columns_ == 0) return;
  const std::size_t used = std::min(stride, channels_);
  const std::int64_t first = firstBucket();
  for (std::size_t row = 0; row < t_ns.size(); ++row) {
    const std::int64_t t = t_ns[row];
    const std::int64_t b = bucket_of(t, bucket_ns_);
    if (b < first || b > last_bucket_) continue;
    const std::size_t slot = slotOf(b);
    const float* v = values.data() + row * stride;
    for (std::size_t ch = 0; ch < used; ++ch) {
      const float x = v[ch];
      if (std::isnan(x)) continue;
      const std::size_t at = ch * columns_ + slot;
      DecimatedColumn& col = ring_[at];
      if (col.count == 0) {
        col.first = col.min = col.max = col.last = x;
        first_t_ns_[at] = last_t_ns_[at] = t;
      } else {
        col.min = std::min(col.min, x);
        col.max = std::max(col.max, x);
        if (t < first_t_ns_[at]) {
          col.first = x;
          first_t_ns_[at] = t;
        }
        if (t >= last_t_ns_[at]) {
          col.last = x;
          last_t_ns_[at] = t;
        }
      }
      ++col.count;
    }
  }
}

void BucketDecimator::copyColumns(std::vector<DecimatedColumn>& out) const {
  out.resize(ring_.size());
  if (columns_ == 0) return;
  // The oldest shown bucket's slot starts each channel's copy; the ring wraps once.
  const std::size_t oldest = slotOf(firstBucket());
  const auto head = static_cast<std::ptrdiff_t>(columns_ - oldest);
  for (std::size_t ch = 0; ch < channels_; ++ch) {
    const auto src = ring_.begin() + static_cast<std::ptrdiff_t>(ch * columns_);
    const auto dst = out.begin() + static_cast<std::ptrdiff_t>(ch * columns_);
    std::copy(src + static_cast<std::ptrdiff_t>(oldest),
              src + static_cast<std::ptrdiff_t>(columns_), dst);
    std::copy(src, src + static_cast<std::ptrdiff_t>(oldest), dst + head);
  }
}

}  // namespace seedumi
