#pragma once
// What a simulation loop that records in lockstep needs from the recorder:
// the recorder's queues never block (live capture must not stall a driver),
// so a sim loop, which may run faster than the writer, waits for room
// instead of letting samples drop; and its samples carry sim time on the
// device clock and anchor + sim time on the host clock, consistent across
// streams. Used by `seedumi collect` and by policy rollouts on the sim.
#include <string>

#include "core/recorder/recorder.hpp"
#include "core/samples/samples.hpp"

namespace seedumi {

// Returns once the stream's queue is under half full, or the recorder failed.
void wait_for_queue_room(const Recorder& recorder, StreamKind kind);

// Sim time on both clocks: device = sim, host = anchor + sim.
struct SimClock {
  TimeNs anchor_ns = 0;  // host time of sim time 0
  Timestamp at(TimeNs sim_ns) const { return {sim_ns, anchor_ns + sim_ns}; }
};

// One event at sim time, after waiting for room in the events queue.
void record_sim_event(Recorder& recorder, const SimClock& clock, EventKind kind, TimeNs sim_ns,
                      const std::string& text);

}  // namespace seedumi
