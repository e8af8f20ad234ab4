#pragma once
// The shared timeline of a replay: maps positions in the episode (ns since
// its first sample) to host times now, at a speed factor, with pause and
// seek. The table and frame threads both wait on it, so a pause, a seek or a
// stop wakes them at once instead of after their current sleep.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "core/time/clock.hpp"

namespace seedumi::replay_detail {

enum class WaitResult : std::uint8_t { Due = 0, Seeked, Stopped };

class ReplayClock {
 public:
  ReplayClock(double speed, TimeNs duration_ns) : speed_(speed), duration_ns_(duration_ns) {}

  // Starts (or restarts after stop) the clock from the current position. A
  // new generation: the threads started next begin with a clean count.
  void run() {
    std::lock_guard lock(mutex_);
    stopping_ = false;
    anchor_wall_ns_ = monotonic_now_ns();
    done_count_ = 0;
    ++generation_;
  }
  void request_stop() {
    std::lock_guard lock(mutex_);
    anchor_pos_ns_ = position_locked(monotonic_now_ns());
    anchor_wall_ns_ = monotonic_now_ns();
    stopping_ = true;
    cv_.notify_all();
  }
  void pause() {
    std::lock_guard lock(mutex_);
    if (paused_) return;
    anchor_pos_ns_ = position_locked(monotonic_now_ns());
    anchor_wall_ns_ = monotonic_now_ns();
    paused_ = true;
    cv_.notify_all();
  }
  void resume() {
    std::lock_guard lock(mutex_);
    if (!paused_) return;
    anchor_wall_ns_ = monotonic_now_ns();
    paused_ = false;
    cv_.notify_all();
  }
  void seek(TimeNs position_ns) {
    std::lock_guard lock(mutex_);
    seek_locked(position_ns, monotonic_now_ns());
  }
  void set_speed(double speed) {
    std::lock_guard lock(mutex_);
    const TimeNs now = monotonic_now_ns();
    anchor_pos_ns_ = position_locked(now);
    anchor_wall_ns_ = now;
    speed_ = speed;
    cv_.notify_all();
  }

  // A thread that played everything reports it; the last of `threads` to do
  // so either restarts the timeline at 0 (loop, without a gap: position 0
  // falls where the end would have) or marks the replay finished.
  void report_done(std::uint64_t generation, int threads, bool loop) {
    std::lock_guard lock(mutex_);
    if (generation != generation_ || stopping_) return;
    if (++done_count_ < threads) return;
    if (loop) {
      const TimeNs end_wall = wall_for_locked(duration_ns_);
      ++loops_;
      seek_locked(0, end_wall);
    } else {
      finished_ = true;
      anchor_pos_ns_ = duration_ns_;
      anchor_wall_ns_ = monotonic_now_ns();
      cv_.notify_all();
    }
  }

  // Blocks until the sample at position_ns is due. On Due, *scheduled_ns is
  // the host time it was due at: the re-based timestamp the sample carries.
  WaitResult wait_due(TimeNs position_ns, std::uint64_t generation, TimeNs* scheduled_ns) {
    std::unique_lock lock(mutex_);
    for (;;) {
      if (stopping_) return WaitResult::Stopped;
      if (generation != generation_) return WaitResult::Seeked;
      if (paused_) {
        cv_.wait(lock);
        continue;
      }
      const TimeNs due = wall_for_locked(position_ns);
      if (monotonic_now_ns() >= due) {
        *scheduled_ns = due;
        return WaitResult::Due;
      }
      // steady_clock is CLOCK_MONOTONIC on Linux, the clock monotonic_now_ns reads.
      cv_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due)));
    }
  }
  // Blocks until a seek, a loop restart or a stop changes the generation.
  WaitResult wait_new_generation(std::uint64_t generation) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return stopping_ || generation != generation_; });
    return stopping_ ? WaitResult::Stopped : WaitResult::Seeked;
  }

  std::uint64_t generation() const {
    std::lock_guard lock(mutex_);
    return generation_;
  }
  TimeNs seek_target_ns() const {
    std::lock_guard lock(mutex_);
    return anchor_pos_ns_;
  }
  TimeNs position_ns() const {
    std::lock_guard lock(mutex_);
    return position_locked(monotonic_now_ns());
  }
  double speed() const {
    std::lock_guard lock(mutex_);
    return speed_;
  }
  bool paused() const {
    std::lock_guard lock(mutex_);
    return paused_;
  }
  bool finished() const {
    std::lock_guard lock(mutex_);
    return finished_;
  }
  std::uint64_t loops() const {
    std::lock_guard lock(mutex_);
    return loops_;
  }

 private:
  TimeNs position_locked(TimeNs wall_ns) const {
    if (finished_) return duration_ns_;
    if (paused_ || stopping_) return anchor_pos_ns_;
    const double advanced = double(wall_ns - anchor_wall_ns_) * speed_;
    const TimeNs pos = anchor_pos_ns_ + static_cast<TimeNs>(std::llround(advanced));
    return pos < 0 ? 0 : (pos > duration_ns_ ? duration_ns_ : pos);
  }
  TimeNs wall_for_locked(TimeNs position_ns) const {
    const double ahead = double(position_ns - anchor_pos_ns_) / speed_;
    return anchor_wall_ns_ + static_cast<TimeNs>(std::llround(ahead));
  }
  void seek_locked(TimeNs position_ns, TimeNs wall_ns) {
    anchor_pos_ns_ =
        position_ns < 0 ? 0 : (position_ns > duration_ns_ ? duration_ns_ : position_ns);
    anchor_wall_ns_ = wall_ns;
    finished_ = false;
    done_count_ = 0;
    ++generation_;
    cv_.notify_all();
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  double speed_;
  TimeNs duration_ns_;
  TimeNs anchor_pos_ns_ = 0;
  TimeNs anchor_wall_ns_ = 0;
  bool paused_ = false;
  bool stopping_ = true;  // until run()
  bool finished_ = false;
  int done_count_ = 0;
  std::uint64_t generation_ = 0;
  std::uint64_t loops_ = 0;
};

}  // namespace seedumi::replay_detail
