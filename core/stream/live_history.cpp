#include "core/stream/live_history.hpp"

#include <algorithm>

namespace seedumi {

LiveHistory::LiveHistory(std::size_t width, std::size_t capacity_rows)
    : width_(width),
      capacity_(capacity_rows),
      slots_(capacity_rows + 1),
      times_(new std::atomic<TimeNs>[slots_]),
      values_(new std::atomic<float>[slots_ * width]) {
  for (std::size_t i = 0; i < slots_; ++i) times_[i].store(0, std::memory_order_relaxed);
  for (std::size_t i = 0; i < slots_ * width; ++i) values_[i].store(0.f, std::memory_order_relaxed);
}

void LiveHistory::push(TimeNs t_host_ns, const double* values) {
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  const std::size_t slot = static_cast<std::size_t>(head % slots_);
  times_[slot].store(t_host_ns, std::memory_order_relaxed);
  for (std::size_t c = 0; c < width_; ++c) {
    values_[slot * width_ + c].store(static_cast<float>(values[c]), std::memory_order_relaxed);
  }
  head_.store(head + 1, std::memory_order_release);
}

HistorySnapshot LiveHistory::snapshot_since(TimeNs since_ns) const {
  HistorySnapshot snap;
  snap.width = width_;
  const std::uint64_t head = head_.load(std::memory_order_acquire);
  const std::uint64_t oldest = head > capacity_ ? head - capacity_ : 0;
  // Binary search the first retained row at or after since_ns (times are increasing).
  std::uint64_t lo = oldest;
  std::uint64_t hi = head;
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (times_[mid % slots_].load(std::memory_order_relaxed) < since_ns) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  const std::size_t n = static_cast<std::size_t>(head - lo);
  snap.t_host_ns.resize(n);
  snap.values.resize(n * width_);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t slot = static_cast<std::size_t>((lo + i) % slots_);
    snap.t_host_ns[i] = times_[slot].load(std::memory_order_relaxed);
    for (std::size_t c = 0; c < width_; ++c) {
      snap.values[i * width_ + c] = values_[slot * width_ + c].load(std::memory_order_relaxed);
    }
  }
  // Rows the writer overwrote while we copied are dropped from the front.
  std::atomic_thread_fence(std::memory_order_acquire);
  const std::uint64_t head_after = head_.load(std::memory_order_acquire);
  // One spare slot: the writer's half-written row head_after reuses the slot of
  // row head_after - capacity - 1, which no snapshot returns.
  const std::uint64_t valid_from = head_after > capacity_ ? head_after - capacity_ : 0;
  if (valid_from > lo) {
    const std::size_t skip = std::min<std::size_t>(n, static_cast<std::size_t>(valid_from - lo));
    snap.t_host_ns.erase(snap.t_host_ns.begin(),
                         snap.t_host_ns.begin() + static_cast<std::ptrdiff_t>(skip));
    snap.values.erase(snap.values.begin(),
                      snap.values.begin() + static_cast<std::ptrdiff_t>(skip * width_));
  }
  return snap;
}

}  // namespace seedumi
