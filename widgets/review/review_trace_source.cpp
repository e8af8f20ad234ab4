#include "widgets/review/review_trace_source.hpp"

#include <algorithm>

namespace seedumi {

void ReviewTraceSource::setTracks(const JointTrack* human, const JointTrack* robot) {
  tracks_[static_cast<int>(TraceSide::Human)] = human;
  tracks_[static_cast<int>(TraceSide::Robot)] = robot;
}

TraceSamples ReviewTraceSource::samples_since(TraceSide side, std::int64_t since_ns) const {
  TraceSamples out;
  const JointTrack* track = tracks_[static_cast<int>(side)];
  if (track == nullptr || since_ns > playhead_ns_) return out;
  out.width = track->width;
  const std::size_t begin = track->first_row_at_or_after(since_ns);
  const std::size_t end = track->first_row_at_or_after(playhead_ns_ + 1);
  if (end <= begin) return out;
  out.t_ns.assign(track->t_ns.begin() + static_cast<std::ptrdiff_t>(begin),
                  track->t_ns.begin() + static_cast<std::ptrdiff_t>(end));
  out.values.assign(track->values_rad.begin() + static_cast<std::ptrdiff_t>(begin * track->width),
                    track->values_rad.begin() + static_cast<std::ptrdiff_t>(end * track->width));
  return out;
}

}  // namespace seedumi
