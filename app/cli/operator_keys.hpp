#pragma once
// The operator's side of `seedumi eval run FILE --rig RIG` on the terminal: the OperatorGate
// (app/pipelines/eval/operator_run.hpp) as prompts on stderr answered by single keys, read by
// the one terminal reader (KeyboardEStop, which keeps `e` / Esc as the e-stop):
//   at "reset the scene ..., then start":  Enter starts, q pauses the campaign
//   while a rollout runs:                   Enter stops it (it counts), q pauses (it does not)
//   at "success or failure?":               s / f label it, q pauses
// Ctrl-C (the cancel token) or the e-stop answers any prompt with a pause; the run decides.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "app/pipelines/eval/operator_run.hpp"

namespace seedumi::cli {

class TerminalGate final : public OperatorGate {
 public:
  explicit TerminalGate(CancelToken cancel) : cancel_(std::move(cancel)) {}
  void set_estop(const std::atomic<bool>* estop) { estop_ = estop; }
  // From the terminal reader's thread.
  void on_key(char c);

  GateStart await_start(const StartPrompt& prompt) override;
  void rollout_started(const StartPrompt& prompt) override;
  void rollout_ended(const RolloutEpisode& episode) override;
  GateLabel await_label(const LabelPrompt& prompt) override;

  const RolloutFlags& flags() const { return flags_; }

 private:
  // The next key; 0 when Ctrl-C or the e-stop came first.
  char next_key();

  CancelToken cancel_;
  const std::atomic<bool>* estop_ = nullptr;
  RolloutFlags flags_;
  std::mutex mutex_;
  std::condition_variable key_cv_;
  std::deque<char> keys_;
};

}  // namespace seedumi::cli
