#pragma once
// Runs a policy during a rollout without ever blocking the loop that commands
// the hand. The control thread calls observe() at every policy step with the
// observation built for it and command_at() at every hand tick; inference runs
// on the executor's own thread, one request at a time.
//
//   - A step's observation is sent when the schedule asks for it (every step
//     for TemporalEnsemble, every n steps for RecedingHorizon) and no request
//     is in flight; otherwise it is dropped (the next one is fresher).
//   - Commands are interpolated to the hand's rate in the action space:
//     between step k and k + 1, lerp(a_k, a_k+1, fraction) when both are
//     known, a_k alone when a_k+1 is not (never extrapolated).
//   - A step no chunk covers (the chunk is late or missing) is Holding: the
//     caller keeps the hand where it is.
//   - A failed inference (server gone, error frame, bad reply) is Stopped with
//     the policy's reason, and stays stopped.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/policy/chunk_schedule.hpp"
#include "core/policy/policy.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

struct PolicyExecutorConfig {
  ChunkExecutionConfig chunks;
  double policy_fps = 30.0;  // policy steps per second: the dataset's fps
};

enum class ExecutorState : std::uint8_t {
  Running = 1,  // command `action`
  Holding,      // no chunk covers this step: hold the hand (action: the last commanded, if any)
  Stopped,      // the policy failed; stop the rollout (reason in stop_reason)
};
std::string_view executor_state_name(ExecutorState state);

struct ExecutorCommand {
  ExecutorState state = ExecutorState::Holding;
  std::vector<double> action;  // action_width values; empty while nothing was ever commanded
  double step_position = 0.0;  // t * fps: the fractional policy step of this command
  std::string stop_reason;
};

// One inference, for the rollout episode's chunk timing.
struct InferenceRecord {
  std::int64_t step = 0;    // the observation's step (the chunk's first row)
  TimeNs sent_ns = 0;       // rollout-relative times given to observe() / command_at()
  TimeNs received_ns = 0;   // the command_at() that took the chunk in
  double latency_ms = 0.0;  // the worker's wall time around infer()
  double infer_ms = 0.0;    // what the policy reports as its own inference time
  std::size_t horizon = 0;
  std::int64_t first_used_step = 0;  // the first of its rows that was still in the future
};

class PolicyExecutor {
 public:
  // `policy` must outlive the executor. ConfigError for bad config.
  PolicyExecutor(Policy& policy, PolicyExecutorConfig config);
  ~PolicyExecutor();
  PolicyExecutor(const PolicyExecutor&) = delete;
  PolicyExecutor& operator=(const PolicyExecutor&) = delete;

  // Control thread, at step k (t_ns: rollout-relative time of the call).
  void observe(PolicyObservation observation, TimeNs t_ns);
  // Control thread, at every hand tick; t_ns rollout-relative.
  ExecutorCommand command_at(TimeNs t_ns);
  // The inference records since the last call.
  std::vector<InferenceRecord> take_records();
  bool request_in_flight() const;

 private:
  struct Done {
    std::int64_t step = 0;
    TimeNs sent_ns = 0;
    std::optional<PolicyReply> reply;
    std::string error;
    double latency_ms = 0.0;
  };
  void worker_loop();
  void take_finished(TimeNs t_ns);

  Policy& policy_;
  PolicyExecutorConfig config_;
  ChunkSchedule schedule_;
  std::vector<double> last_action_;
  std::optional<std::string> stopped_;
  std::vector<InferenceRecord> records_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<PolicyObservation> pending_;  // handed to the worker
  TimeNs pending_sent_ns_ = 0;
  bool in_flight_ = false;
  bool quit_ = false;
  std::deque<Done> done_;
  std::thread worker_;  // last: started after every member it uses
};

}  // namespace seedumi
