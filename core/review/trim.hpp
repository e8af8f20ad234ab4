#pragma once
// Non-destructive trims: an in and an out point, episode-relative nanoseconds
// (0 = the episode's start anchor), stored in the catalog and never applied to
// the files. Every consumer (review, export) reads the effective span.
#include <optional>
#include <string>

#include "core/time/clock.hpp"

namespace seedumi {

struct TrimSpan {
  std::optional<TimeNs> in_ns;   // nullopt: from the start
  std::optional<TimeNs> out_ns;  // nullopt: to the end
  bool trimmed() const { return in_ns.has_value() || out_ns.has_value(); }
  bool operator==(const TrimSpan&) const = default;
};

// Half-open [begin_ns, end_ns), episode-relative.
struct TimeSpan {
  TimeNs begin_ns = 0;
  TimeNs end_ns = 0;
  TimeNs length_ns() const { return end_ns - begin_ns; }
  bool contains(TimeNs t_ns) const { return t_ns >= begin_ns && t_ns < end_ns; }
  bool operator==(const TimeSpan&) const = default;
};

// The span an export or a review keeps: [in or 0, out or duration).
TimeSpan effective_span(const TrimSpan& trim, TimeNs duration_ns);

// ConfigError naming `episode` and the offending value unless in >= 0,
// out <= duration_ns and (with both set) in < out.
void validate_trim(const TrimSpan& trim, TimeNs duration_ns, const std::string& episode);

// "In at t" / "out at t": the new span, validated as above (so setting the in
// point at or after the out point fails with a message saying so).
TrimSpan trim_with_in(const TrimSpan& trim, TimeNs in_ns, TimeNs duration_ns,
                      const std::string& episode);
TrimSpan trim_with_out(const TrimSpan& trim, TimeNs out_ns, TimeNs duration_ns,
                       const std::string& episode);

// "12.345 s", for messages.
std::string format_seconds(TimeNs t_ns);

}  // namespace seedumi
