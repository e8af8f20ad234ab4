#pragma once
// Policy rollouts on the simulated robot hand (issue 13): the policy's
// observation is built by LiveObservation (the exporter's rules) from the
// sim's robot-side encoders and its fisheye, inference runs on the
// PolicyExecutor's thread, its chunks are executed (temporal ensemble or
// receding horizon), interpolated to the hand's 1 kHz and passed through the
// CommandGuard to the hand. Each rollout is a `rollout` episode.
//
// Scene: the task scenes (drivers/sim/tasks) script the OPERATOR's hand and
// cannot be driven by a policy, so rollouts run on the default robot scene
// (resources/sim/scene.xml, the sim robot hand, no arm). A task name given is
// recorded as the episode's task; no detector runs there, so the success
// label is left to the operator (`seedumi label`). The wrist part of an action
// is recorded but moves nothing (the sim rig has no arm).
//
// Time: the sim steps 1 ms at a time and never runs ahead of the wall clock,
// so inference latency costs sim time as it would cost robot time (a slow
// server makes the hand hold, as on the real rig). Every timestamp is sim
// time laid onto the monotonic clock at the episode's start (as collect does).
//
// Ends: the duration, the policy failing (Stopped: the server went away, an
// error frame...), a guard fault, the e-stop (the hand is disabled at once),
// or the cancel token (Ctrl-C): the hand holds its last checked command and
// the episode is closed and filed, noted with why it ended.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/export/sample_contract.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/policy/chunk_schedule.hpp"
#include "core/policy/policy.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

enum class RolloutEnd : std::uint8_t {
  Completed = 1,  // ran for the whole duration
  PolicyStopped,  // the policy failed: RolloutEpisode::reason says how
  GuardFault,
  EStopped,
  Cancelled,
};
std::string_view rollout_end_name(RolloutEnd end);

struct RolloutOptions {
  std::string task;       // catalog task, recorded only (see above); may be empty
  std::string condition;  // "T", "P-", "P+" (the training data's), recorded
  std::string mapping;    // the mapping behind the training data, recorded
  std::string prompt;     // sent to language-conditioned policies
  int episodes = 1;
  std::uint64_t seed = 1;  // recorded; the robot scene starts at rest
  double duration_s = 10.0;
  SampleOptions sample;  // the dataset's contract: fps, image size, wrist representation
  ChunkExecutionConfig chunks;
  std::string operator_name = "policy";
  std::string rig = "sim";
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
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;
};

struct RolloutReport {
  std::string session_uid;
  std::vector<RolloutEpisode> episodes;
  bool cancelled = false;
  std::string render_mode;
};

using RolloutProgress = std::function<void(const RolloutEpisode&, int done, int total)>;

// Runs options.episodes rollouts of `policy` into the store and catalog.
// `estop` may be null; when set from any thread the hand is disabled at once
// and the run ends.
RolloutReport run_sim_rollouts(EpisodeStore& store, Catalog& catalog, Policy& policy,
                               const RolloutOptions& options, CancelToken cancel,
                               const std::atomic<bool>* estop = nullptr,
                               const RolloutProgress& progress = {});

}  // namespace seedumi
