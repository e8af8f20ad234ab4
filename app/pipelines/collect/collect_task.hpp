#pragma once
// Collecting task demonstrations on the simulated rig, in lockstep: the task
// simulation (drivers/sim/tasks) steps 1 ms at a time and the fisheye is
// rendered for every camera tick (30 per sim second) before the simulation
// moves on, so no frame is ever dropped; the recorder's queues push back
// instead of dropping. Every timestamp is sim time: device time is the sim
// clock, host time is the sim clock laid onto the monotonic clock at the
// episode's start, the same for every stream. It runs as fast as the machine
// allows (faster or slower than real time).
//
// Each episode carries, in its header's extra fields, the task, its seed,
// the start poses, the operator's draws and the detector's name; its events
// stream has the scripted actions (Mark) and the detector's verdict (Label);
// the catalog gets the success label and a note naming the detector. The
// operator's later S/F labels (studio, `seedumi label`) simply overwrite it.
//
// Two methods share that one loop (collect_task.cpp; the per-method part is a
// LockstepDemo, lockstep_demo.hpp):
//  - Human: the virtual operator's own demo (human_demo episodes, the
//    operator's scene is recorded);
//  - Teleop: the virtual operator teleoperates the robot hand through the
//    TeleopLoop and a learned mapping, with the sim's transport and servo
//    delays (collect_teleop.cpp); teleoperation episodes, the robot's scene
//    is recorded and judged.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"
#include "core/teleop/teleop_stats.hpp"
#include "drivers/sim/sim_rig_config.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {

enum class CollectVideo : std::uint8_t { Record = 0, Off };
enum class CollectMethod : std::uint8_t { Human = 0, Teleop };

class TeleopMapper;

// Condition T on the sim: what drives the robot hand.
struct CollectTeleopOptions {
  // The learned mapping (load_learned_teleop_mapper); must outlive the run. Its uid is the
  // episodes' mapping_uid.
  TeleopMapper* mapper = nullptr;
  // Delays of the external command path; nullopt: the task file's "latency" section.
  std::optional<SimLatencyParams> latency;
};

struct CollectOptions {
  TaskSpec task;
  int episodes = 1;
  std::uint64_t seed = 1;  // episode i uses episode_seed(seed, i)
  std::string operator_name = "sim_operator";
  std::string rig = "sim";  // the rig's name, for the header and the session
  CollectVideo video = CollectVideo::Record;
  double fps = 30.0;
  std::string codec;  // empty: the recorder's default
  CollectMethod method = CollectMethod::Human;
  CollectTeleopOptions teleop;  // method Teleop only
};

// The seed of episode `index` (0-based) of a run with `seed`.
std::uint64_t episode_seed(std::uint64_t seed, int index);

struct CollectedEpisode {
  std::string uid;
  std::filesystem::path folder;
  std::uint64_t seed = 0;
  TaskVerdict verdict;
  double sim_duration_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t frames = 0;
  std::uint64_t encoder_samples = 0;
  std::uint64_t dropped = 0;  // over every stream; lockstep keeps it 0
  EpisodeStatus status = EpisodeStatus::Complete;
  // Teleop: the loop's figures on the sim clock (lockstep: the loop's own work takes no sim
  // time), and the wall-clock cost of one loop step (what it would add live).
  std::optional<TeleopStats> teleop;
  LatencySummary step_wall;
};

struct CollectReport {
  std::string session_uid;
  std::vector<CollectedEpisode> episodes;
  int successes = 0;
  bool cancelled = false;
  double wall_s = 0.0;
  double sim_s = 0.0;
  std::string render_mode;                  // "opengl (<backend>)" or "degraded (<why>)", "off"
  std::string mapping_uid;                  // teleop: the mapping that drove every episode
  std::optional<SimLatencyParams> latency;  // teleop: the delays applied
  LatencySummary step_wall;                 // teleop: over every loop step of the run
  double success_rate() const {
    return episodes.empty() ? 0.0
                            : static_cast<double>(successes) / static_cast<double>(episodes.size());
  }
};

// Called after each episode (on the caller's thread).
using CollectProgress = std::function<void(const CollectedEpisode&, int done, int total)>;

// Records options.episodes demos (options.method) into the store and the catalog.
// ConfigError for a bad task, an unknown catalog task or a teleop run without a mapper;
// a cancel stops
// after the episode in progress is filed (it is kept, labelled by the detector
// as far as it got, and noted as cancelled).
CollectReport collect_task_demos(EpisodeStore& store, Catalog& catalog,
                                 const CollectOptions& options, CancelToken cancel,
                                 const CollectProgress& progress = {});

}  // namespace seedumi
