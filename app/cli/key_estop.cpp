#include "app/cli/key_estop.hpp"

#include <poll.h>
#include <unistd.h>

#include <iostream>

namespace seedumi::cli {

bool is_estop_key(char c) {
  return c == 'e' || c == 'E' || c == '\x1b';
}

KeyboardEStop::KeyboardEStop(int fd, std::string message, std::function<void(char)> other_key)
    : fd_(fd), message_(std::move(message)), other_key_(std::move(other_key)) {
  if (::isatty(fd_) != 1 || ::tcgetattr(fd_, &saved_) != 0) return;
  termios raw = saved_;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);  // ISIG kept: Ctrl-C stays a signal
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (::tcsetattr(fd_, TCSANOW, &raw) != 0) return;
  state_ = KeyWatch::Watching;
  watcher_ = std::thread([this] { watch(); });
}

KeyboardEStop::~KeyboardEStop() {
  done_ = true;
  if (watcher_.joinable()) watcher_.join();
  if (state_ == KeyWatch::Watching) ::tcsetattr(fd_, TCSANOW, &saved_);
}

void KeyboardEStop::watch() {
  // Polls with a short timeout so the destructor never waits on a key.
  while (!done_.load()) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 && (p.revents & POLLIN) == 0) return;
    char buf[64];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0) continue;
    if (n == 0) return;  // the terminal went away
    for (ssize_t i = 0; i < n; ++i) {
      if (!is_estop_key(buf[i])) {
        if (other_key_) other_key_(buf[i]);
      } else if (!pressed_.exchange(true)) {
        std::cerr << message_ << std::endl;
      }
    }
  }
}

}  // namespace seedumi::cli
