#include "app/studio/studio_operator_gate.hpp"

#include <QMetaObject>
#include <chrono>

namespace seedumi::studio {

StudioOperatorGate::StudioOperatorGate(QObject* context,
                                       std::shared_ptr<EvalBackend::PromptFn> prompt,
                                       CancelToken cancel, const std::atomic<bool>* estop)
    : context_(context), prompt_(std::move(prompt)), cancel_(std::move(cancel)), estop_(estop) {}

void StudioOperatorGate::answer(OperatorAnswer a) {
  if (flags_.running()) {
    if (a == OperatorAnswer::Stop) flags_.request_stop();
    if (a == OperatorAnswer::Pause) flags_.request_pause();
    return;
  }
  {
    std::lock_guard lock(mutex_);
    answer_ = a;
  }
  cv_.notify_one();
}

void StudioOperatorGate::post(const OperatorPrompt& p) {
  {
    std::lock_guard lock(mutex_);
    answer_.reset();  // only an answer to this prompt counts
  }
  QMetaObject::invokeMethod(
      context_,
      [prompt = prompt_, p] {
        if (*prompt) (*prompt)(p);
      },
      Qt::QueuedConnection);
}

OperatorAnswer StudioOperatorGate::wait_answer() {
  std::unique_lock lock(mutex_);
  while (!answer_) {
    if (cancel_.cancelled() || (estop_ != nullptr && estop_->load())) return OperatorAnswer::Pause;
    cv_.wait_for(lock, std::chrono::milliseconds(50));
  }
  const OperatorAnswer a = *answer_;
  answer_.reset();
  return a;
}

GateStart StudioOperatorGate::await_start(const StartPrompt& p) {
  post({OperatorPrompt::Step::AwaitStart, cell_label(*p.cell), p.rollout, p.of, {}, {}});
  for (;;) {
    const OperatorAnswer a = wait_answer();
    if (a == OperatorAnswer::Start) return GateStart::Start;
    if (a == OperatorAnswer::Pause) return GateStart::Pause;
  }
}

void StudioOperatorGate::rollout_started(const StartPrompt& p) {
  flags_.begin();
  post({OperatorPrompt::Step::Running, cell_label(*p.cell), p.rollout, p.of, {}, {}});
}

void StudioOperatorGate::rollout_ended(const RolloutEpisode&) {
  flags_.end();
}

GateLabel StudioOperatorGate::await_label(const LabelPrompt& p) {
  post({OperatorPrompt::Step::AwaitLabel, cell_label(*p.cell), 0, 0, p.episode_uid, p.end});
  for (;;) {
    const OperatorAnswer a = wait_answer();
    if (a == OperatorAnswer::Success) return GateLabel::Success;
    if (a == OperatorAnswer::Failure) return GateLabel::Failure;
    if (a == OperatorAnswer::Pause) return GateLabel::Pause;
  }
}

}  // namespace seedumi::studio
