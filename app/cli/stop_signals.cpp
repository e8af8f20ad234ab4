#include "app/cli/stop_signals.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

namespace seedumi::cli {
namespace {

// The one piece of process-wide state in the CLI, because a signal handler has
// no other way to reach the program: a self-pipe. The kernel delivers SIGINT to
// any thread that does not block it, and libtorch's OpenBLAS starts threads
// before main with every signal unblocked, so per-thread masks cannot route the
// signal to one waiting thread; a handler that only writes a byte is safe on
// whichever thread runs it.
int stop_pipe[2] = {-1, -1};

void on_stop_signal(int) {
  const int saved = errno;
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = write(stop_pipe[1], &byte, 1);  // full pipe: already pending
  errno = saved;
}

}  // namespace

void install_stop_signals() {
  if (stop_pipe[0] >= 0) return;
  if (pipe2(stop_pipe, O_CLOEXEC | O_NONBLOCK) != 0) return;  // no pipe: Ctrl-C keeps its default
  struct sigaction action {};
  action.sa_handler = &on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupted_within(int timeout_ms) {
  if (stop_pipe[0] < 0) install_stop_signals();
  pollfd fd{stop_pipe[0], POLLIN, 0};
  if (poll(&fd, 1, timeout_ms) <= 0) return false;
  char byte = 0;
  return read(stop_pipe[0], &byte, 1) == 1;
}

}  // namespace seedumi::cli
