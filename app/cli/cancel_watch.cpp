#include "app/cli/cancel_watch.hpp"

#include <iostream>

#include "app/cli/stop_signals.hpp"

namespace seedumi::cli {

CancelWatch::CancelWatch(std::string message) : message_(std::move(message)) {
  install_stop_signals();
  watcher_ = std::thread([this] {
    while (!done_.load()) {
      if (interrupted_within(50)) {
        cancel_.cancel();
        std::cerr << message_ << "\n";
        return;
      }
    }
  });
}

CancelWatch::~CancelWatch() {
  done_.store(true);
  watcher_.join();
}

}  // namespace seedumi::cli
