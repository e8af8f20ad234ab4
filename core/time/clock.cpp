#include "core/time/clock.hpp"

#include <cstdio>
#include <ctime>

namespace seedumi {
namespace {
TimeNs read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
}  // namespace

TimeNs monotonic_now_ns() {
  return read_clock(CLOCK_MONOTONIC);
}
TimeNs realtime_now_ns() {
  return read_clock(CLOCK_REALTIME);
}

ClockAnchor ClockAnchor::now() {
  // Bracket the realtime read between two monotonic reads to halve the error.
  const TimeNs m0 = monotonic_now_ns();
  const TimeNs r = realtime_now_ns();
  const TimeNs m1 = monotonic_now_ns();
  return ClockAnchor{m0 + (m1 - m0) / 2, r};
}

std::string format_utc(TimeNs realtime_ns) {
  const std::time_t seconds = static_cast<std::time_t>(realtime_ns / kNsPerSecond);
  const int millis = static_cast<int>((realtime_ns % kNsPerSecond) / kNsPerMs);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, millis);
  return buf;
}

}  // namespace seedumi
