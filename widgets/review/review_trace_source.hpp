#pragma once
// Feeds a TraceView from an episode in memory instead of a live hub: "now" is
// the playhead, and the samples are those up to it, so the view shows the
// last window before the playhead exactly as the operator saw it live. The
// robot side can come from another episode (a robot replay of this human
// demo), on that episode's own clock.
#include <cstdint>

#include "core/review/review_episode.hpp"
#include "widgets/trace_source.hpp"

namespace seedumi {

class ReviewTraceSource final : public TraceSource {
 public:
  // Tracks are not owned; null means no data on that side.
  void setTracks(const JointTrack* human, const JointTrack* robot);
  void setPlayheadNs(std::int64_t t_ns) { playhead_ns_ = t_ns; }
  std::int64_t playheadNs() const { return playhead_ns_; }

  std::int64_t now_ns() const override { return playhead_ns_; }
  // Rows with since_ns <= t <= playhead.
  TraceSamples samples_since(TraceSide side, std::int64_t since_ns) const override;

 private:
  const JointTrack* tracks_[2] = {nullptr, nullptr};
  std::int64_t playhead_ns_ = 0;
};

}  // namespace seedumi
