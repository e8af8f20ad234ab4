#include "core/recorder/lockstep_recording.hpp"

#include <chrono>
#include <thread>

namespace seedumi {

void wait_for_queue_room(const Recorder& recorder, StreamKind kind) {
  while (!recorder.failed()) {
    const auto c = recorder.counters(kind);
    if (c.queue_depth * 2 < c.queue_capacity) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void record_sim_event(Recorder& recorder, const SimClock& clock, EventKind kind, TimeNs sim_ns,
                      const std::string& text) {
  EventSample e;
  e.t = clock.at(sim_ns);
  e.kind = kind;
  e.text = text;
  wait_for_queue_room(recorder, StreamKind::Events);
  recorder.on_event(e);
}

}  // namespace seedumi
