#pragma once
// The exoskeleton encoder board on a USB serial port (docs/ENCODER_PROTOCOL.md).
// One thread owns the QSerialPort: it reads, decodes, stamps and delivers
// samples, watches for unplugs (read errors, and silence longer than
// no_data_timeout_ms) and reconnects with exponential back-off, by port path
// or by USB serial number. The header stays free of Qt.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "core/protocol/encoder_stream_decoder.hpp"
#include "drivers/interfaces/device.hpp"

class QThread;

namespace seedumi {

struct SerialEncoderConfig {
  // Which port: a path (/dev/ttyACM0, a pty or a symlink to one) or the USB
  // serial number of the board. With both, the serial number is looked up
  // first and the path is the fallback (ptys are never listed by serial number).
  std::string port_path;
  std::string serial_number;
  EncoderSide side = EncoderSide::Human;
  std::string name;                 // empty: "human encoders" / "robot encoders"
  std::int32_t baud_rate = 921600;  // USB CDC ignores it; a UART bridge needs ≥ 550 kbit/s
  // Silence while connected that counts as an unplug. With the 10 ms read
  // poll, detection lands within 100 ms of the last byte (the bound).
  int no_data_timeout_ms = 90;
  int first_data_timeout_ms = 1000;  // grace after opening, before the board streams
  int reconnect_initial_ms = 50;     // back-off: doubles after each failed attempt ...
  int reconnect_max_ms = 2000;       // ... up to this, and resets after a valid frame
  EncoderCalibration calibration;
};

enum class SerialLinkState : std::uint8_t { Stopped = 0, Connecting, Connected, Disconnected };

struct SerialEncoderStats {
  EncoderDecoderCounters decoder;
  SerialLinkState state = SerialLinkState::Stopped;
  std::string port;  // the port open now, or last tried
  std::uint64_t bytes_received = 0;
  std::uint64_t connects = 0;     // successful opens
  std::uint64_t reconnects = 0;   // successful opens after a disconnect
  std::uint64_t disconnects = 0;  // unplugs detected (read error or silence)
  std::uint64_t failed_opens = 0;
  int retry_in_ms = 0;                     // the back-off being waited out now; 0 while connected
  TimeNs last_disconnect_detected_ns = 0;  // monotonic host time of the latest detection
  TimeNs last_byte_ns = 0;                 // monotonic host time of the latest read
  double frame_rate_hz = 0.0;              // valid frames per second, over the last ~0.5 s
};

class SerialEncoderSource : public EncoderSource {
 public:
  SerialEncoderSource(SerialEncoderConfig config, SampleSink& sink);  // ConfigError on a bad config
  ~SerialEncoderSource() override;
  SerialEncoderSource(const SerialEncoderSource&) = delete;
  SerialEncoderSource& operator=(const SerialEncoderSource&) = delete;

  std::string name() const override;
  void start() override;
  void stop() override;
  DeviceStatus status() const override;
  EncoderSide side() const override { return config_.side; }

  SerialEncoderStats stats() const;
  const SerialEncoderConfig& config() const { return config_; }

 private:
  class Worker;  // lives on the port thread; defined in the .cpp
  friend class Worker;
  void publish(const SerialEncoderStats& stats, DeviceStatus status);
  // Sleeps up to duration_ms; returns false when stop() was called.
  bool wait_unless_stopped(int duration_ms);

  SerialEncoderConfig config_;
  SampleSink& sink_;
  std::unique_ptr<QThread> thread_;
  std::atomic<bool> stop_requested_{false};
  mutable std::mutex mutex_;  // guards stats_, status_ and the stop wake-up
  std::condition_variable wake_;
  SerialEncoderStats stats_;
  DeviceStatus status_{StatusLevel::Warning, "stopped"};
};

std::string_view serial_link_state_name(SerialLinkState state);

}  // namespace seedumi
