#pragma once
// The one cancel convention of every long job (calibration, replay, export, rollouts): the
// caller keeps a CancelSource, hands its token to the job, and the job polls cancelled() at
// its own safe points (a tick, an epoch, an episode). A default token never cancels, so a job
// run from a test or a script needs no flag. Copies share the one flag; polling is a relaxed
// atomic load, cheap enough for a 1 kHz loop.
#include <atomic>
#include <memory>

namespace seedumi {

class CancelToken {
 public:
  CancelToken() = default;  // never cancelled
  bool cancelled() const { return flag_ != nullptr && flag_->load(std::memory_order_relaxed); }
  // For the few callees that still take a flag pointer (nullptr when this token never cancels).
  const std::atomic<bool>* flag() const { return flag_.get(); }

 private:
  friend class CancelSource;
  explicit CancelToken(std::shared_ptr<std::atomic<bool>> flag) : flag_(std::move(flag)) {}
  std::shared_ptr<std::atomic<bool>> flag_;
};

// Owned by whoever may stop the job (a Cancel button, the CLI's Ctrl-C watch).
class CancelSource {
 public:
  CancelSource() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  CancelToken token() const { return CancelToken(flag_); }
  void cancel() { flag_->store(true); }
  // Re-arms for the next job; tokens handed out before see the reset too.
  void reset() { flag_->store(false); }
  bool cancelled() const { return flag_->load(); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

}  // namespace seedumi
