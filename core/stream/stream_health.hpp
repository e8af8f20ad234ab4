#pragma once
// Per-stream health as the operator sees it: rate, counts, queue depth, age of
// the last sample. Amber above 1 % drops, red above 5 % (OBS's convention).
#include <cstdint>
#include <string>
#include <vector>

#include "core/samples/samples.hpp"

namespace seedumi {

enum class HealthLevel : std::uint8_t { Ok = 0, Warning, Error };
std::string_view health_level_name(HealthLevel level);

inline constexpr double kDropWarningFraction = 0.01;
inline constexpr double kDropErrorFraction = 0.05;

struct StreamHealth {
  StreamKind kind = StreamKind::HumanEncoders;
  std::string name;
  double rate_hz = 0.0;  // measured from arrivals over the last second or so
  double nominal_rate_hz = 0.0;
  std::uint64_t received = 0;  // arrivals since start (live) or in this episode (recording)
  std::uint64_t written = 0;   // rows written to the episode file
  std::uint64_t dropped = 0;   // samples the recorder could not queue
  std::size_t queue_depth = 0;
  std::size_t queue_capacity = 0;
  TimeNs last_sample_age_ns = -1;  // -1: nothing received yet
  double drop_fraction() const {
    const std::uint64_t offered = written + dropped + queue_depth;
    return offered == 0 ? 0.0 : double(dropped) / double(offered);
  }
  HealthLevel level() const;
};

struct HealthReport {
  TimeNs at_ns = 0;
  bool recording = false;
  std::string recorder_error;  // non-empty when the recorder stopped on a write error
  std::vector<StreamHealth> streams;
};

}  // namespace seedumi
