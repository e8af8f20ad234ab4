#pragma once
// Adapters from core types to the widgets' small data interfaces. The widgets
// never see a hub or a report; these functions are the only place that does.
#include <cstdint>
#include <optional>

#include <QImage>

#include "core/stream/stream_hub.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/health_panel.hpp"
#include "widgets/trace_source.hpp"

namespace seedumi::studio {

class StudioRig;

// Encoder traces of both exoskeleton units, straight from the hub's live histories.
class HubTraceSource final : public TraceSource {
 public:
  explicit HubTraceSource(const StreamHub& hub) : hub_(hub) {}
  std::int64_t now_ns() const override;
  TraceSamples samples_since(TraceSide side, std::int64_t since_ns) const override;

 private:
  const StreamHub& hub_;
};

// One channel per hand joint, named and ranged from the hand layout.
std::vector<TraceChannel> hand_trace_channels();

// The level comes from core (StreamHealth::level()), so the thresholds live in one place.
HealthRowLevel row_level(HealthLevel level);
HealthSnapshot health_snapshot(const HealthReport& report);

// Turns successive hub frames into what the fisheye view shows; converts a
// frame only when a new one arrived.
class FisheyeFeed {
 public:
  struct Update {
    bool new_frame = false;
    QImage image;  // valid when new_frame
    FrameStats stats;
  };
  Update poll(const StreamHub& hub, const HealthReport& report);

 private:
  std::uint64_t shown_frames_received_ = 0;
};

// The Health panel's teleoperation block, from the loop's stats; none when not teleoperating.
std::optional<TeleopHealth> teleop_health(StudioRig& rig);

}  // namespace seedumi::studio
