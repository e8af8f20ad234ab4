#pragma once
// The keyboard e-stop of a command that drives a hand from a terminal
// (`seedumi rollout`): while it runs, `e` or Esc is the e-stop. The terminal
// is switched to non-canonical, no-echo input so a key acts at once without
// Enter; signals stay on, so Ctrl-C is still the clean stop (CancelWatch).
// The terminal's settings are restored by the destructor, so on every path
// out of the command (its end, an error, Ctrl-C). Not a terminal (a pipe, a
// file, /dev/null): no watch; flag() stays false.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include <termios.h>

namespace seedumi::cli {

enum class KeyWatch : std::uint8_t { Off = 0, Watching };

class KeyboardEStop {
 public:
  // `fd`: the terminal (STDIN_FILENO). `message`: printed on stderr at the e-stop. `other_key`
  // (may be empty) gets every other key, on the watcher's thread: the operator's keys of
  // `seedumi eval run --rig` share the one reader of the terminal.
  KeyboardEStop(int fd, std::string message, std::function<void(char)> other_key = {});
  ~KeyboardEStop();
  KeyboardEStop(const KeyboardEStop&) = delete;
  KeyboardEStop& operator=(const KeyboardEStop&) = delete;

  KeyWatch state() const { return state_; }
  // Set (and left set) once `e` or Esc was read; what run_sim_rollouts takes as its e-stop.
  const std::atomic<bool>& flag() const { return pressed_; }

 private:
  void watch();

  int fd_;
  std::string message_;
  std::function<void(char)> other_key_;
  KeyWatch state_ = KeyWatch::Off;
  termios saved_{};
  std::atomic<bool> pressed_{false};
  std::atomic<bool> done_{false};
  std::thread watcher_;
};

// True for the e-stop keys: `e`, `E` and Esc.
bool is_estop_key(char c);

}  // namespace seedumi::cli
