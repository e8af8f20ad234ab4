// The keyboard e-stop against a pseudo-terminal: `e` or Esc sets the flag,
// other keys do not; the terminal is in non-canonical no-echo mode while the
// watch runs and gets its settings back when it ends; on a pipe there is no
// watch at all.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <sys/ioctl.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "app/cli/key_estop.hpp"

using namespace seedumi::cli;

namespace {

struct Pty {
  int master = -1;
  int slave = -1;
  Pty() { EXPECT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0); }
  ~Pty() {
    ::close(master);
    ::close(slave);
  }
  void type(const char* keys) const {
    ASSERT_EQ(::write(master, keys, std::strlen(keys)), static_cast<ssize_t>(std::strlen(keys)));
  }
  tcflag_t lflag() const {
    termios t{};
    EXPECT_EQ(::tcgetattr(slave, &t), 0);
    return t.c_lflag;
  }
};

// Waits for the watcher to have read everything typed (the pty's input queue empty), so a "not
// set" below is after the key was seen, not before.
void drain(const Pty& pty) {
  for (int i = 0; i < 400; ++i) {
    int pending = 0;
    ::ioctl(pty.slave, FIONREAD, &pending);
    if (pending == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

bool wait_for(const std::atomic<bool>& flag) {
  for (int i = 0; i < 500 && !flag.load(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return flag.load();
}

}  // namespace

TEST(KeyboardEStop, EOrEscOnTheTerminalIsTheEStopAndTheTerminalIsRestored) {
  Pty pty;
  const tcflag_t before = pty.lflag();
  ASSERT_NE(before & ICANON, 0u);
  for (const char* key : {"e", "\x1b"}) {
    SCOPED_TRACE(key);
    {
      KeyboardEStop keys(pty.slave, "test: e-stop");
      ASSERT_EQ(keys.state(), KeyWatch::Watching);
      EXPECT_EQ(pty.lflag() & (ICANON | ECHO), 0u);  // a key acts without Enter, unechoed
      EXPECT_NE(pty.lflag() & ISIG, 0u);             // Ctrl-C stays a signal
      pty.type("xq \r");
      drain(pty);
      EXPECT_FALSE(keys.flag().load()) << "a key that is not the e-stop stopped";
      pty.type(key);
      EXPECT_TRUE(wait_for(keys.flag()));
    }
    EXPECT_EQ(pty.lflag(), before) << "the terminal's settings were not restored";
  }
}

TEST(KeyboardEStop, NoTerminalNoWatch) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  {
    KeyboardEStop keys(p[0], "test: e-stop");
    EXPECT_EQ(keys.state(), KeyWatch::Off);
    ASSERT_EQ(::write(p[1], "e", 1), 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(keys.flag().load());
  }
  char c = 0;
  ::fcntl(p[0], F_SETFL, O_NONBLOCK);  // a wrongly running watch took the key: fail, not hang
  EXPECT_EQ(::read(p[0], &c, 1), 1) << "the watch read from a pipe";
  ::close(p[0]);
  ::close(p[1]);
}

TEST(KeyboardEStop, TheEStopKeys) {
  EXPECT_TRUE(is_estop_key('e'));
  EXPECT_TRUE(is_estop_key('E'));
  EXPECT_TRUE(is_estop_key('\x1b'));
  EXPECT_FALSE(is_estop_key('q'));
  EXPECT_FALSE(is_estop_key('\n'));
}
