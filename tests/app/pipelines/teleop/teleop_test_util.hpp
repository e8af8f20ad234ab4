#pragma once
// Test doubles for the teleoperation loop: a hand that follows its target at once and counts
// what it is told, and helpers that make a human sample stream.
#include <mutex>
#include <optional>

#include "core/safety/hand_port.hpp"
#include "core/stream/sample_sink.hpp"

namespace seedumi::test {

class FakeHand final : public HandPort {
 public:
  explicit FakeHand(JointVector start_rad) : position_rad_(start_rad) {}
  void enable() override {
    std::lock_guard lock(mutex_);
    enabled_ = true;
  }
  void disable() override {
    std::lock_guard lock(mutex_);
    enabled_ = false;
    ++disables_;
  }
  void set_targets(const JointVector& position_rad) override {
    std::lock_guard lock(mutex_);
    position_rad_ = position_rad;
    ++targets_;
  }
  std::optional<JointStateSample> latest_state() const override {
    std::lock_guard lock(mutex_);
    JointStateSample s;
    s.t = {0, 0};
    s.position_rad = position_rad_;
    return s;
  }
  std::uint32_t fault_bits() const override { return 0; }

  JointVector position() const {
    std::lock_guard lock(mutex_);
    return position_rad_;
  }
  std::uint64_t targets() const {
    std::lock_guard lock(mutex_);
    return targets_;
  }
  bool enabled() const {
    std::lock_guard lock(mutex_);
    return enabled_;
  }
  int disables() const {
    std::lock_guard lock(mutex_);
    return disables_;
  }

 private:
  mutable std::mutex mutex_;
  JointVector position_rad_{};
  std::uint64_t targets_ = 0;
  bool enabled_ = false;
  int disables_ = 0;
};

inline EncoderSample human_sample(TimeNs device_ns, TimeNs host_ns, const JointVector& e,
                                  std::uint32_t seq) {
  EncoderSample s;
  s.t = {device_ns, host_ns};
  s.seq = seq;
  s.angle_rad = e;
  return s;
}

}  // namespace seedumi::test
