#pragma once
// Runs a producer one step ahead of its consumer on a thread of its own: the
// exporter decodes and resizes frame k+1 while frame k is being written, so the
// two halves of the work use both cores (bench_export). Items live in a fixed
// ring of slots that are reused, so nothing is allocated per item once the
// slots' buffers have grown.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace seedumi {

template <class T>
class Prefetcher {
 public:
  // Fills the slot it is given and returns true, or returns false at the end.
  // It runs on the prefetch thread only; what it throws reaches next().
  using Produce = std::function<bool(T&)>;

  // `slots` >= 2: one held by the consumer, the others filled ahead.
  Prefetcher(std::size_t slots, Produce produce)
      : slots_(slots < 2 ? 2 : slots), produce_(std::move(produce)) {
    thread_ = std::thread([this] { run(); });
  }
  // Stops the producer after the item it is on and waits for it.
  ~Prefetcher() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  Prefetcher(const Prefetcher&) = delete;
  Prefetcher& operator=(const Prefetcher&) = delete;

  // The next item, valid until the next call; nullptr at the end. Rethrows
  // what the producer threw, after the items it produced before that.
  T* next() {
    std::unique_lock lock(mutex_);
    if (held_) {
      head_ = (head_ + 1) % slots_.size();
      held_ = false;
      changed_.notify_all();
    }
    changed_.wait(lock, [this] { return filled_ > 0 || done_; });
    if (filled_ > 0) {
      --filled_;
      held_ = true;
      return &slots_[head_];
    }
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return nullptr;
  }

 private:
  void run() {
    std::size_t tail = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return stop_ || filled_ + (held_ ? 1 : 0) < slots_.size(); });
        if (stop_) return;
      }
      // The slot at `tail` is neither filled nor held: only this thread touches it.
      bool more = false;
      std::exception_ptr error;
      try {
        more = produce_(slots_[tail]);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      if (error || !more) {
        error_ = error;
        done_ = true;
        changed_.notify_all();
        return;
      }
      tail = (tail + 1) % slots_.size();
      ++filled_;
      changed_.notify_all();
    }
  }

  std::vector<T> slots_;
  Produce produce_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t head_ = 0;    // the consumer's next slot (the held one while held_)
  std::size_t filled_ = 0;  // produced, not yet handed out
  bool held_ = false;
  bool done_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace seedumi
