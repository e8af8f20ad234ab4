// `seedumi encoders` in-process: against a pty fed at 1 kHz with bit flips and
// garbage it reports frames, CRC errors, resyncs and gaps as JSON; a missing
// port is a clear error, not a hang.
#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli/cmd_encoders.hpp"
#include "core/errors.hpp"
#include "core/protocol/encoder_board_emulator.hpp"
#include "tests/drivers/serial/pty_board.hpp"

namespace seedumi {
namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun run_cli(std::vector<std::string> args) {
  CLI::App app{"seedumi"};
  app.require_subcommand(1);
  cli::GlobalOptions global;
  cli::Runner run;
  cli::add_encoders_command(app, run);
  args.insert(args.begin(), "seedumi");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(int(argv.size()), argv.data());
  std::ostringstream captured;
  auto* old = std::cout.rdbuf(captured.rdbuf());
  CliRun r;
  try {
    r.exit_code = run(global);
  } catch (...) {
    std::cout.rdbuf(old);
    throw;
  }
  std::cout.rdbuf(old);
  r.out = captured.str();
  return r;
}

TEST(CmdEncoders, ReportsCountersOfALiveImpairedStreamAsJson) {
  testing::PtyBoard pty;
  EncoderBoardConfig cfg;
  cfg.impairments.bit_flip_probability = 0.05;
  cfg.impairments.garbage_probability = 0.05;
  cfg.seed = 3;
  EncoderBoardEmulator board(cfg);
  std::atomic<bool> stop{false};
  std::thread writer([&] {  // the board streams at 1 kHz from before the command starts
    auto due = std::chrono::steady_clock::now();
    std::vector<std::uint8_t> bytes;
    while (!stop.load()) {
      bytes.clear();
      board.emit_next(bytes);
      pty.write_all(bytes, 50);  // nobody reading yet: the pty buffer may be full
      due += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(due);
    }
  });
  const CliRun r = run_cli({"encoders", "--port", pty.slave_name(), "--seconds", "1.5", "--json"});
  stop = true;
  writer.join();
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::printf("%s\n", r.out.c_str());
  EXPECT_GT(j["frames_decoded"].get<std::uint64_t>(), 100u);
  EXPECT_GT(j["crc_errors"].get<std::uint64_t>(), 0u);
  EXPECT_GT(j["resyncs"].get<std::uint64_t>(), 0u);
  EXPECT_GT(j["sequence_gaps"].get<std::uint64_t>(), 0u);  // each flipped frame is a gap
  EXPECT_GT(j["rate_hz"].get<double>(), 0.0);
  EXPECT_GT(j["device_rate_hz"].get<double>(), 0.0);
  EXPECT_EQ(j["port"], pty.slave_name());
  // The level depends on the last 100 ms (a stalled writer thread reads as a
  // silent board), so only its shape is checked here.
  EXPECT_TRUE(j["status"]["level"] == "ok" || j["status"]["level"] == "warning" ||
              j["status"]["level"] == "error");
  EXPECT_FALSE(j["status"]["text"].get<std::string>().empty());
  for (const char* key : {"header_errors", "bytes_discarded", "frames_missed", "channel_errors",
                          "disconnects", "reconnects", "bytes_received"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(CmdEncoders, PlainTextNamesEveryCounter) {
  testing::PtyBoard pty;
  const CliRun r = run_cli({"encoders", "--port", pty.slave_name(), "--seconds", "0.3"});
  EXPECT_EQ(r.exit_code, 1);  // nothing sent: no valid frame
  for (const char* label : {"frames decoded  0", "CRC errors", "resyncs", "sequence gaps", "rate",
                            "status          warning: connected to"}) {
    EXPECT_NE(r.out.find(label), std::string::npos) << label << "\n" << r.out;
  }
}

TEST(CmdEncoders, BadArgumentsAreClearErrors) {
  EXPECT_THROW(run_cli({"encoders", "--port", "/dev/seedumi-no-such-port", "--seconds", "1"}),
               IoError);
  EXPECT_THROW(run_cli({"encoders", "--port", "/dev/null", "--seconds", "0"}), ConfigError);
  EXPECT_THROW(run_cli({"encoders", "--seconds", "1"}), ConfigError);
  EXPECT_THROW(run_cli({"encoders", "--port", "/dev/null", "--side", "left"}), ConfigError);
}

}  // namespace
}  // namespace seedumi
