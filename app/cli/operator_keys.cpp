#include "app/cli/operator_keys.hpp"

#include <chrono>
#include <iostream>

namespace seedumi::cli {
namespace {

bool is_enter(char c) {
  return c == '\n' || c == '\r';
}

}  // namespace

void TerminalGate::on_key(char c) {
  if (flags_.running()) {
    if (is_enter(c) && flags_.request_stop())
      std::cerr << "eval: stopping the rollout (it counts; label it next)" << std::endl;
    if ((c == 'q' || c == 'Q') && flags_.request_pause())
      std::cerr << "eval: pausing: the rollout is filed as cancelled and redone on resume"
                << std::endl;
    return;
  }
  {
    std::lock_guard lock(mutex_);
    keys_.push_back(c);
  }
  key_cv_.notify_one();
}

char TerminalGate::next_key() {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (cancel_.cancelled() || (estop_ && estop_->load())) return 0;
    if (!keys_.empty()) {
      const char c = keys_.front();
      keys_.pop_front();
      return c;
    }
    key_cv_.wait_for(lock, std::chrono::milliseconds(50));
  }
}

GateStart TerminalGate::await_start(const StartPrompt& p) {
  std::cerr << "eval: reset the scene for " << cell_label(*p.cell) << " rollout " << p.rollout
            << " of " << p.of << " (campaign " << p.done << "/" << p.planned
            << " done), then press Enter to start (q: pause)" << std::endl;
  for (;;) {
    const char c = next_key();
    if (is_enter(c)) return GateStart::Start;
    if (c == 0 || c == 'q' || c == 'Q') return GateStart::Pause;
  }
}

void TerminalGate::rollout_started(const StartPrompt& p) {
  flags_.begin();
  std::cerr << "eval: " << cell_label(*p.cell) << " rollout " << p.rollout << " of " << p.of
            << " running: Enter stops it, q pauses, press e or Esc to e-stop" << std::endl;
}

void TerminalGate::rollout_ended(const RolloutEpisode&) {
  flags_.end();
  std::lock_guard lock(mutex_);
  keys_.clear();  // nothing typed during the rollout answers the next prompt
}

GateLabel TerminalGate::await_label(const LabelPrompt& p) {
  std::cerr << "eval: " << cell_label(*p.cell) << " " << p.episode_uid << " ended " << p.end
            << (p.reason.empty() ? "" : " (" + p.reason + ")")
            << ": success or failure? (s / f, q: pause)" << std::endl;
  for (;;) {
    const char c = next_key();
    if (c == 's' || c == 'S') return GateLabel::Success;
    if (c == 'f' || c == 'F') return GateLabel::Failure;
    if (c == 0 || c == 'q' || c == 'Q') return GateLabel::Pause;
  }
}

}  // namespace seedumi::cli
