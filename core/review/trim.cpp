#include "core/review/trim.hpp"

#include <cstdio>

#include "core/errors.hpp"

namespace seedumi {

TimeSpan effective_span(const TrimSpan& trim, TimeNs duration_ns) {
  return {trim.in_ns.value_or(0), trim.out_ns.value_or(duration_ns)};
}

std::string format_seconds(TimeNs t_ns) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3f s", static_cast<double>(t_ns) * 1e-9);
  return text;
}

void validate_trim(const TrimSpan& trim, TimeNs duration_ns, const std::string& episode) {
  const std::string who = "trim of episode " + episode + ": ";
  if (trim.in_ns && *trim.in_ns < 0) {
    throw ConfigError(who + "in point " + format_seconds(*trim.in_ns) + " is before the start");
  }
  if (trim.in_ns && *trim.in_ns >= duration_ns) {
    throw ConfigError(who + "in point " + format_seconds(*trim.in_ns) + " is not before the end (" +
                      format_seconds(duration_ns) + ")");
  }
  if (trim.out_ns && *trim.out_ns <= 0) {
    throw ConfigError(who + "out point " + format_seconds(*trim.out_ns) +
                      " is not after the start");
  }
  if (trim.out_ns && *trim.out_ns > duration_ns) {
    throw ConfigError(who + "out point " + format_seconds(*trim.out_ns) + " is after the end (" +
                      format_seconds(duration_ns) + ")");
  }
  if (trim.in_ns && trim.out_ns && *trim.in_ns >= *trim.out_ns) {
    throw ConfigError(who + "in point " + format_seconds(*trim.in_ns) +
                      " must come before the out point " + format_seconds(*trim.out_ns));
  }
}

TrimSpan trim_with_in(const TrimSpan& trim, TimeNs in_ns, TimeNs duration_ns,
                      const std::string& episode) {
  TrimSpan next = trim;
  next.in_ns = in_ns;
  validate_trim(next, duration_ns, episode);
  return next;
}

TrimSpan trim_with_out(const TrimSpan& trim, TimeNs out_ns, TimeNs duration_ns,
                       const std::string& episode) {
  TrimSpan next = trim;
  next.out_ns = out_ns;
  validate_trim(next, duration_ns, episode);
  return next;
}

}  // namespace seedumi
