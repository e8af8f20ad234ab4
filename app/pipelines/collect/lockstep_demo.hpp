#pragma once
// The method-specific part of one collected episode (collect_task.cpp runs the rest: the
// session, the episode files, the header extras, the lockstep fisheye, the verdict's filing):
// a task simulation that advances 1 ms per tick and records the side the method records.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/pipelines/collect/collect_task.hpp"
#include "core/recorder/lockstep_recording.hpp"

namespace seedumi {

class LockstepDemo {
 public:
  virtual ~LockstepDemo() = default;

  // The demo's draws, for the episode header.
  virtual std::uint64_t seed() const = 0;
  virtual const std::vector<TaskStartPose>& start_poses() const = 0;
  virtual const std::map<std::string, double>& operator_draws() const = 0;
  virtual std::string detector_name() const = 0;
  // Method-specific header fields (the mapping, the delays); called once before recording.
  virtual void add_header_fields(EpisodeHeader& header) const = 0;

  // The recorded side's scene: what the fisheye shows and the detector judges.
  virtual const mjModel& scene_model() const = 0;
  virtual const mjData& scene_data() const = 0;

  // Sim time: ticks of 1 ms, the scripted operator's length.
  virtual std::uint64_t ticks() const = 0;
  virtual std::uint64_t total_ticks() const = 0;
  bool done() const { return ticks() >= total_ticks(); }
  TimeNs time_ns() const { return static_cast<TimeNs>(ticks()) * kNsPerMs; }

  // Called once, at sim time 0, after the episode's files opened.
  virtual void begin(Recorder& recorder, const SimClock& clock) = 0;
  // One tick, its samples into the recorder (after waiting for room); the operator's action
  // that began on it, if any.
  virtual std::optional<std::string> tick(Recorder& recorder, const SimClock& clock) = 0;
  // The recorded side's detector, as far as the demo got.
  virtual TaskVerdict verdict() const = 0;
  // After the last tick: fills the method's figures (teleop stats) into the summary.
  virtual void finish(CollectedEpisode& out) = 0;
  // The encoder stream whose rows CollectedEpisode::encoder_samples counts.
  virtual StreamKind encoder_stream() const = 0;
};

// Teleop (collect_teleop.cpp): demo `index` of the run with options.seed; every loop step's
// wall-clock cost also goes into run_step_wall (the run's figure).
std::unique_ptr<LockstepDemo> make_teleop_demo(const CollectOptions& options, int index,
                                               LatencyRecorder& run_step_wall);

// The delays a teleop run applies: options.teleop.latency or the task file's.
SimLatencyParams teleop_latency(const CollectOptions& options);

}  // namespace seedumi
