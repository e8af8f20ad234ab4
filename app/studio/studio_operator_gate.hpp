#pragma once
// The Evaluation dock's OperatorGate (app/pipelines/eval/operator_run.hpp): the run's thread
// posts each prompt to the GUI thread (the panel shows it) and waits for the operator's button;
// while a rollout runs, Stop and Pause set the rollout's flags instead. A cancel (the backend's
// destructor, a pause with no prompt shown) answers any prompt with Pause.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include <QObject>

#include "app/pipelines/eval/operator_run.hpp"
#include "widgets/eval/eval_backend.hpp"

namespace seedumi::studio {

class StudioOperatorGate final : public OperatorGate {
 public:
  // `context`: a QObject on the GUI thread that outlives the gate; prompts are queued to it.
  // `estop` (may be null) wakes a prompt: an e-stop at a prompt answers Pause, and the run then
  // ends EStopped (run_operator_campaign checks the flag after every prompt).
  StudioOperatorGate(QObject* context, std::shared_ptr<EvalBackend::PromptFn> prompt,
                     CancelToken cancel, const std::atomic<bool>* estop = nullptr);

  // GUI thread: the operator's answer to the prompt shown.
  void answer(OperatorAnswer answer);

  GateStart await_start(const StartPrompt& prompt) override;
  void rollout_started(const StartPrompt& prompt) override;
  void rollout_ended(const RolloutEpisode& episode) override;
  GateLabel await_label(const LabelPrompt& prompt) override;

  const RolloutFlags& flags() const { return flags_; }

 private:
  void post(const OperatorPrompt& prompt);
  OperatorAnswer wait_answer();  // Pause when cancelled first

  QObject* context_;
  std::shared_ptr<EvalBackend::PromptFn> prompt_;
  CancelToken cancel_;
  const std::atomic<bool>* estop_ = nullptr;
  RolloutFlags flags_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<OperatorAnswer> answer_;
};

}  // namespace seedumi::studio
