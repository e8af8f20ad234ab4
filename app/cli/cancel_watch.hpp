#pragma once
// Ctrl-C / SIGTERM as the cancel token for a long calibration job: install_stop_signals() makes a
// signal a pending stop, and a watcher thread turns it into the flag the job polls, printing
// one line on stderr. Scoped: the watcher ends with the object.
#include <atomic>
#include <string>
#include <thread>

#include "core/jobs/cancel_token.hpp"

namespace seedumi::cli {

class CancelWatch {
 public:
  // `message`: printed on stderr when the first signal arrives.
  explicit CancelWatch(std::string message);
  ~CancelWatch();
  CancelWatch(const CancelWatch&) = delete;
  CancelWatch& operator=(const CancelWatch&) = delete;

  CancelToken token() const { return cancel_.token(); }
  bool cancelled() const { return cancel_.cancelled(); }

 private:
  CancelSource cancel_;
  std::atomic<bool> done_{false};
  std::string message_;
  std::thread watcher_;
};

}  // namespace seedumi::cli
