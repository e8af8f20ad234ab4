// seedumi encoders --port PATH [--serial SN] --seconds N [--json]
// Exit code 0 when at least one valid frame arrived, 1 when none did (the
// status says why), 2 on a bad argument or a port that does not exist.
#include "app/cli/cmd_encoders.hpp"
#include "app/cli/stop_signals.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "drivers/serial/serial_encoder_source.hpp"

namespace seedumi::cli {
namespace {

struct EncodersOptions {
  std::string port;
  std::string serial;
  double seconds = 5.0;
  bool json = false;
  std::string side = "human";
};

// Counts what the driver delivers; called from the port thread.
class CountingSink : public SampleSink {
 public:
  void on_encoders(EncoderSide, const EncoderSample& s) override {
    std::lock_guard lock(mutex_);
    // Board time between consecutive samples; a jump back or of over a second
    // (a reconnect, a rebooted board) is not board time spent streaming.
    const TimeNs step_ns = s.t.device_ns - previous_device_ns_;
    if (samples_ > 0 && step_ns > 0 && step_ns < kNsPerSecond) {
      device_span_ns_ += step_ns;
      ++device_steps_;
    }
    previous_device_ns_ = s.t.device_ns;
    ++samples_;
  }
  void on_command(const JointCommandSample&) override {}
  void on_joint_state(const JointStateSample&) override {}
  void on_pose(const PoseSample&) override {}
  void on_frame(const FrameSample&) override {}
  void on_event(const EventSample&) override {}

  // Valid frames per second of the board's own clock: immune to how the host batches reads.
  double device_rate_hz() const {
    std::lock_guard lock(mutex_);
    return device_span_ns_ > 0 ? double(device_steps_) * 1e9 / double(device_span_ns_) : 0.0;
  }

 private:
  mutable std::mutex mutex_;
  std::uint64_t samples_ = 0;
  std::uint64_t device_steps_ = 0;
  TimeNs device_span_ns_ = 0;
  TimeNs previous_device_ns_ = 0;
};

std::string_view level_name(StatusLevel level) {
  switch (level) {
    case StatusLevel::Ok:
      return "ok";
    case StatusLevel::Warning:
      return "warning";
    case StatusLevel::Error:
      return "error";
  }
  return "unknown";
}

int run_encoders(const GlobalOptions& global, const EncodersOptions& o) {
  if (o.port.empty() && o.serial.empty())
    throw ConfigError("encoders: give --port PATH or --serial SN");
  if (!(o.seconds > 0) || !std::isfinite(o.seconds))
    throw ConfigError("encoders: --seconds must be > 0");
  if (o.side != "human" && o.side != "robot") {
    throw ConfigError("encoders: --side must be human or robot, not '" + o.side + "'");
  }
  std::error_code ec;
  if (o.serial.empty() && !std::filesystem::exists(o.port, ec)) {
    throw IoError("encoders: serial port " + o.port + " does not exist");
  }
  install_stop_signals();
  SerialEncoderConfig cfg;
  cfg.port_path = o.port;
  cfg.serial_number = o.serial;
  cfg.side = o.side == "human" ? EncoderSide::Human : EncoderSide::Robot;
  CountingSink sink;
  SerialEncoderSource source(cfg, sink);
  const TimeNs t0 = monotonic_now_ns();
  const TimeNs end_ns = t0 + TimeNs(o.seconds * 1e9);
  source.start();
  TimeNs next_report = t0 + kNsPerSecond;
  bool interrupted = false;
  while (monotonic_now_ns() < end_ns) {
    if (interrupted_within(20)) {
      interrupted = true;
      break;
    }
    if (monotonic_now_ns() >= next_report) {
      std::cerr << "[" << (next_report - t0) / kNsPerSecond << "/" << o.seconds << " s] "
                << source.status().text << std::endl;
      next_report += kNsPerSecond;
    }
  }
  const double elapsed_s = double(monotonic_now_ns() - t0) * 1e-9;
  const DeviceStatus status = source.status();  // before stop(): the link as it was
  const SerialEncoderStats st = source.stats();
  source.stop();
  const auto& c = st.decoder;
  const double rate_hz = double(c.frames_decoded) / elapsed_s;
  if (global.json || o.json) {
    std::cout << nlohmann::json{{"port", st.port},
                                {"seconds", elapsed_s},
                                {"interrupted", interrupted},
                                {"frames_decoded", c.frames_decoded},
                                {"crc_errors", c.crc_errors},
                                {"header_errors", c.header_errors},
                                {"resyncs", c.resyncs},
                                {"bytes_discarded", c.bytes_discarded},
                                {"sequence_gaps", c.sequence_gaps},
                                {"frames_missed", c.frames_missed},
                                {"sequence_backwards", c.sequence_backwards},
                                {"channel_errors", c.channel_errors},
                                {"parity_errors", c.parity_errors},
                                {"bytes_received", st.bytes_received},
                                {"disconnects", st.disconnects},
                                {"reconnects", st.reconnects},
                                {"rate_hz", rate_hz},
                                {"device_rate_hz", sink.device_rate_hz()},
                                {"status",
                                 {{"level", level_name(status.level)}, {"text", status.text}}}}
                     .dump(2)
              << std::endl;
  } else {
    char rates[96];
    std::snprintf(rates, sizeof rates, "%.1f Hz (board clock %.1f Hz)", rate_hz,
                  sink.device_rate_hz());
    std::cout << "port            " << st.port << "\n"
              << "frames decoded  " << c.frames_decoded << "\n"
              << "CRC errors      " << c.crc_errors << "\n"
              << "header errors   " << c.header_errors << "\n"
              << "resyncs         " << c.resyncs << " (" << c.bytes_discarded
              << " bytes discarded)\n"
              << "sequence gaps   " << c.sequence_gaps << " (" << c.frames_missed
              << " frames missed)\n"
              << "channel errors  " << c.channel_errors << " flags, " << c.parity_errors
              << " parity\n"
              << "disconnects     " << st.disconnects << " (" << st.reconnects << " reconnects)\n"
              << "rate            " << rates << "\n"
              << "status          " << level_name(status.level) << ": " << status.text << "\n";
  }
  if (c.frames_decoded == 0) {
    std::cerr << "seedumi: no valid encoder frame in " << elapsed_s << " s: " << status.text
              << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_encoders_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<EncodersOptions>();
  auto* cmd =
      app.add_subcommand("encoders", "decode a live encoder board stream and report its health");
  cmd->add_option("--port", opts->port, "serial port path (/dev/ttyACM0, a pty or a symlink)");
  cmd->add_option("--serial", opts->serial,
                  "USB serial number of the board (found among listed ports)");
  cmd->add_option("--seconds", opts->seconds, "how long to listen");
  cmd->add_option("--side", opts->side, "human | robot (which exoskeleton unit)");
  cmd->add_flag("--json", opts->json, "machine-readable output");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_encoders(g, *opts); }; });
}

}  // namespace seedumi::cli
