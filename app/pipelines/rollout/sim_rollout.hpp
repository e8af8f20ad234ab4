#pragma once
// Policy rollouts on the simulated rig (issue 13): the policy's observation
// is built by LiveObservation (the exporter's rules) from the sim's
// robot-side encoders, its fisheye and the arm's wrist pose, inference runs
// on the PolicyExecutor's thread, its chunks are executed (temporal ensemble
// or receding horizon), interpolated to the hand's 1 kHz and passed through
// the CommandGuard to the hand; the action's wrist part (decoded by the
// export's sample contract: absolute or relative to the pose at the start,
// axis-angle or 6-D) is the arm's target. Each rollout is a `rollout` episode.
//
// Scene (rollout_scene.hpp): with a sim task (RolloutOptions::sim_task, or
// `task` naming one: spray, ball, wipe) each rollout runs on that task's scene,
// episode i from the randomised start of seed task_episode_seed(seed, i) (so
// rollout seed s episode i starts where `seedumi collect --seed s` put its
// episode i), for the task's duration, judged by the task's detector on the
// robot's scene: the verdict goes into the events (Label), the header and the
// catalog's success label, as collect does for demos. A rollout ends early at
// the detector's first success (checked every 100 ms of sim time): what
// follows could only undo it by an accident of the open loop, and it saves
// the time of the rest of the episode. Without a task, rollouts run on the
// default robot scene (the hand alone, no arm, no detector: the success label
// is left to the operator, `seedumi label`), for duration_s.
//
// Time: the sim steps 1 ms at a time and never runs ahead of the wall clock,
// so inference latency costs sim time as it would cost robot time (a slow
// server makes the hand hold, as on the real rig). Every timestamp is sim
// time laid onto the monotonic clock at the episode's start (as collect does).
//
// Ends: the duration (or the detector's success), the policy failing
// (Stopped: the server went away, an error frame...), a guard fault, the
// e-stop (the hand is disabled at once), or the cancel token (Ctrl-C): the
// hand holds its last checked command and the episode is closed and filed,
// noted with why it ended (and judged by the detector as far as it got).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/export/sample_contract.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/policy/chunk_schedule.hpp"
#include "core/policy/policy.hpp"
#include "core/storage/episode_store.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {

enum class RolloutEnd : std::uint8_t {
  Completed = 1,  // ran for the whole duration
  PolicyStopped,  // the policy failed: RolloutEpisode::reason says how
  GuardFault,
  EStopped,
  Cancelled,
  OperatorStopped,  // live rigs: the operator ended it (counts; the operator labels it)
};
std::string_view rollout_end_name(RolloutEnd end);

struct RolloutOptions {
  // A sim task's name (spray, ball, wipe: its scene, start and detector), or any other catalog
  // task: recorded only, on the default scene. May be empty.
  std::string task;
  std::string condition;  // "T", "P-", "P+" (the training data's), recorded
  std::string mapping;    // the mapping behind the training data, recorded
  std::string prompt;     // sent to language-conditioned policies
  int episodes = 1;
  std::uint64_t seed = 1;    // task scenes: episode i starts from task_episode_seed(seed, i)
  double duration_s = 10.0;  // the default scene's; a task scene runs for the task's duration
  SampleOptions sample;      // the dataset's contract: fps, image size, wrist representation
  ChunkExecutionConfig chunks;
  std::string operator_name = "policy";
  std::string rig = "sim";
  // The sim task, given directly (a test's shortened duration); overrides `task`. Last, so
  // positional initialisation of the fields above still compiles.
  std::optional<TaskSpec> sim_task;
  // ConfigError naming the field.
  void validate() const;
};

struct RolloutEpisode {
  std::string uid;
  std::filesystem::path folder;
  RolloutEnd end = RolloutEnd::Completed;
  std::string reason;
  double sim_duration_s = 0.0;
  double wall_s = 0.0;
  std::int64_t policy_steps = 0;  // observations built
  std::size_t inferences = 0;
  double latency_p50_ms = 0.0;  // the executor's wall time around infer()
  double latency_p99_ms = 0.0;
  double hold_s = 0.0;  // sim time in which no chunk covered the step
  // Live rollouts (live_rollout.hpp): hand commands the guard sent, and control ticks that
  // started more than 1 ms after their wall-clock deadline.
  std::uint64_t commands_sent = 0;
  std::uint64_t late_ticks = 0;
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;
  // Task scenes: the task, the demo seed and start the rollout began from, the detector's verdict.
  std::string sim_task;
  std::uint64_t task_seed = 0;
  std::vector<TaskStartPose> start;
  std::optional<TaskVerdict> verdict;
  int sim_instabilities = 0;  // times the robot's simulation went unstable (see the notes)
};

struct RolloutReport {
  std::string session_uid;
  std::vector<RolloutEpisode> episodes;
  bool cancelled = false;
  std::string render_mode;
  int successes = 0;  // episodes the task's detector judged a success
};

// The sim task `options` name (sim_task, else `task` when resources/sim/tasks/<task>.json
// exists); nullopt: the default scene.
std::optional<TaskSpec> rollout_task(const RolloutOptions& options);

using RolloutProgress = std::function<void(const RolloutEpisode&, int done, int total)>;

// Runs options.episodes rollouts of `policy` into the store and catalog.
// `estop` may be null; when set from any thread the hand is disabled at once
// and the run ends.
RolloutReport run_sim_rollouts(EpisodeStore& store, Catalog& catalog, Policy& policy,
                               const RolloutOptions& options, CancelToken cancel,
                               const std::atomic<bool>* estop = nullptr,
                               const RolloutProgress& progress = {});

}  // namespace seedumi
