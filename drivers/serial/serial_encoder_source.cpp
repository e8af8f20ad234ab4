#include "drivers/serial/serial_encoder_source.hpp"

#include <QSerialPort>
#include <QSerialPortInfo>
#include <QThread>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr int kPollMs = 10;  // read wait: bounds stop() and watchdog latency
constexpr TimeNs kPublishEveryNs = 20 * kNsPerMs;
constexpr TimeNs kRateWindowNs = 500 * kNsPerMs;

std::string to_std(const QString& s) {
  return s.toLocal8Bit().toStdString();
}

std::string format_ms(int ms) {
  char buf[32];
  if (ms >= 1000 && ms % 1000 == 0) {
    std::snprintf(buf, sizeof buf, "%d s", ms / 1000);
  } else if (ms >= 1000) {
    std::snprintf(buf, sizeof buf, "%.1f s", ms / 1000.0);
  } else {
    std::snprintf(buf, sizeof buf, "%d ms", ms);
  }
  return buf;
}

// Why the worker is about to wait before trying the port again.
enum class RetryCause : std::uint8_t { PortNotFound = 0, OpenFailed, LinkLost };

std::string error_counts(const EncoderDecoderCounters& c) {
  return std::to_string(c.crc_errors) + " CRC errors, " + std::to_string(c.header_errors) +
         " header errors";
}

}  // namespace

std::string_view serial_link_state_name(SerialLinkState state) {
  switch (state) {
    case SerialLinkState::Stopped:
      return "stopped";
    case SerialLinkState::Connecting:
      return "connecting";
    case SerialLinkState::Connected:
      return "connected";
    case SerialLinkState::Disconnected:
      return "disconnected";
  }
  return "unknown";
}

// Everything that runs on the port thread. The QSerialPort is created,
// used and destroyed here only.
class SerialEncoderSource::Worker {
 public:
  explicit Worker(SerialEncoderSource& owner) : owner_(owner), config_(owner.config_) {}

  void run() {
    int backoff_ms = config_.reconnect_initial_ms;
    bool was_disconnected = false;
    while (!stopping()) {
      std::string port;
      std::string why;
      if (!resolve_port(port, why)) {
        retry_after(why, RetryCause::PortNotFound, backoff_ms);
        continue;
      }
      QSerialPort serial;
      serial.setPortName(QString::fromStdString(port));
      stats_.port = port;
      if (!serial.open(QIODevice::ReadOnly)) {
        retry_after("cannot open " + port + ": " + to_std(serial.errorString()),
                    RetryCause::OpenFailed, backoff_ms);
        continue;
      }
      // A USB CDC board ignores these; a UART bridge needs them. Failure is not fatal on a pty.
      serial.setBaudRate(config_.baud_rate);
      serial.setDataBits(QSerialPort::Data8);
      serial.setParity(QSerialPort::NoParity);
      serial.setStopBits(QSerialPort::OneStop);
      serial.setFlowControl(QSerialPort::NoFlowControl);
      serial.clearError();
      ++stats_.connects;
      if (was_disconnected) ++stats_.reconnects;
      decoder_.reset_stream();
      stats_.state = SerialLinkState::Connected;
      stats_.retry_in_ms = 0;
      publish({StatusLevel::Warning, "connected to " + port + ", waiting for data"});

      const std::string reason = read_until_lost(serial, backoff_ms);
      serial.close();
      if (stopping()) break;
      was_disconnected = true;
      ++stats_.disconnects;
      stats_.state = SerialLinkState::Disconnected;
      retry_after("unplugged from " + port + " (" + reason + ")", RetryCause::LinkLost, backoff_ms);
    }
    stats_.state = SerialLinkState::Stopped;
    stats_.frame_rate_hz = 0.0;
    stats_.retry_in_ms = 0;
    publish({StatusLevel::Warning, "stopped"});
  }

 private:
  bool stopping() const { return owner_.stop_requested_.load(); }

  void publish(DeviceStatus status) {
    stats_.decoder = decoder_.counters();
    owner_.publish(stats_, std::move(status));
    last_publish_ns_ = monotonic_now_ns();
  }

  bool resolve_port(std::string& port, std::string& why) {
    if (!config_.serial_number.empty()) {
      const QString wanted = QString::fromStdString(config_.serial_number);
      for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts()) {
        if (info.serialNumber() == wanted) {
          port = to_std(info.systemLocation());
          return true;
        }
      }
      if (config_.port_path.empty()) {
        why = "no serial port with USB serial number " + config_.serial_number + " is plugged in";
        return false;
      }
    }
    port = config_.port_path;
    return true;
  }

  // Waits out the back-off (doubling it for next time) with the reason in the status.
  void retry_after(const std::string& why, RetryCause cause, int& backoff_ms) {
    if (stats_.state != SerialLinkState::Disconnected) stats_.state = SerialLinkState::Connecting;
    if (cause != RetryCause::LinkLost) ++stats_.failed_opens;
    stats_.frame_rate_hz = 0.0;
    stats_.retry_in_ms = backoff_ms;
    publish({StatusLevel::Error, why + ", retrying in " + format_ms(backoff_ms)});
    if (!owner_.wait_unless_stopped(backoff_ms)) return;
    backoff_ms = std::min(backoff_ms * 2, config_.reconnect_max_ms);
  }

  // Reads and delivers until the port fails, goes silent or stop() is called;
  // returns why the link was lost, in words.
  std::string read_until_lost(QSerialPort& serial, int& backoff_ms) {
    const TimeNs opened_ns = monotonic_now_ns();
    TimeNs last_data_ns = opened_ns;
    TimeNs last_frame_ns = 0;
    bool any_data = false;
    TimeNs window_start_ns = opened_ns;
    std::uint64_t window_frames = 0;
    std::vector<DecodedEncoderFrame> frames;
    while (!stopping()) {
      serial.waitForReadyRead(kPollMs);
      const TimeNs now_ns = monotonic_now_ns();
      // Bytes read before an error are still good: take them first.
      if (serial.bytesAvailable() > 0) {
        const QByteArray data = serial.readAll();
        frames.clear();
        decoder_.feed(std::span(reinterpret_cast<const std::uint8_t*>(data.constData()),
                                std::size_t(data.size())),
                      frames);
        for (const auto& f : frames) {
          owner_.sink_.on_encoders(config_.side, to_encoder_sample(f, config_.calibration, now_ns));
        }
        stats_.bytes_received += std::uint64_t(data.size());
        stats_.last_byte_ns = now_ns;
        last_data_ns = now_ns;
        any_data = true;
        if (!frames.empty()) {
          last_frame_ns = now_ns;
          window_frames += frames.size();
          backoff_ms =
              config_.reconnect_initial_ms;  // a healthy link earns a quick retry next time
        }
      }
      const QSerialPort::SerialPortError error = serial.error();
      if (error == QSerialPort::TimeoutError) {
        serial.clearError();
      } else if (error != QSerialPort::NoError) {
        stats_.last_disconnect_detected_ns = now_ns;
        // A hung-up tty reads 0 bytes, so Qt's errno text for a ReadError is stale
        // ("Inappropriate ioctl for device"): say what it means instead.
        if (error == QSerialPort::ResourceError)
          return "device removed: " + to_std(serial.errorString());
        return "read failed: port closed or removed";
      }
      const int limit_ms = any_data ? config_.no_data_timeout_ms : config_.first_data_timeout_ms;
      if (now_ns - last_data_ns > TimeNs(limit_ms) * kNsPerMs) {
        stats_.last_disconnect_detected_ns = now_ns;
        return "no data for " + format_ms(limit_ms);
      }
      if (now_ns - window_start_ns >= kRateWindowNs) {
        stats_.frame_rate_hz = double(window_frames) * 1e9 / double(now_ns - window_start_ns);
        window_start_ns = now_ns;
        window_frames = 0;
      }
      if (now_ns - last_publish_ns_ >= kPublishEveryNs) {
        publish(connected_status(now_ns, last_frame_ns, any_data));
      }
    }
    return "stopped";
  }

  DeviceStatus connected_status(TimeNs now_ns, TimeNs last_frame_ns, bool any_data) const {
    const std::string& port = stats_.port;
    const auto& c = decoder_.counters();
    if (!any_data) return {StatusLevel::Warning, "connected to " + port + ", waiting for data"};
    if (last_frame_ns == 0 ||
        now_ns - last_frame_ns > TimeNs(config_.no_data_timeout_ms) * kNsPerMs) {
      return {StatusLevel::Warning, "connected to " + port +
                                        ", receiving bytes but no valid frame (" + error_counts(c) +
                                        ")"};
    }
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.0f Hz", stats_.frame_rate_hz);
    return {StatusLevel::Ok, "connected to " + port + ", " + rate + ", " + error_counts(c) + ", " +
                                 std::to_string(c.frames_missed) + " frames missed"};
  }

  SerialEncoderSource& owner_;
  const SerialEncoderConfig& config_;
  EncoderStreamDecoder decoder_;
  SerialEncoderStats stats_;
  TimeNs last_publish_ns_ = 0;
};

SerialEncoderSource::SerialEncoderSource(SerialEncoderConfig config, SampleSink& sink)
    : config_(std::move(config)), sink_(sink) {
  if (config_.port_path.empty() && config_.serial_number.empty()) {
    throw ConfigError("serial encoder source: give a port path or a USB serial number");
  }
  if (config_.no_data_timeout_ms <= 0 || config_.first_data_timeout_ms <= 0) {
    throw ConfigError("serial encoder source " + config_.port_path +
                      ": data timeouts must be > 0 ms");
  }
  if (config_.reconnect_initial_ms <= 0 ||
      config_.reconnect_max_ms < config_.reconnect_initial_ms) {
    throw ConfigError("serial encoder source " + config_.port_path +
                      ": reconnect back-off needs 0 < initial <= max");
  }
  if (config_.baud_rate <= 0) {
    throw ConfigError("serial encoder source " + config_.port_path + ": baud rate must be > 0");
  }
}

SerialEncoderSource::~SerialEncoderSource() {
  stop();
}

std::string SerialEncoderSource::name() const {
  if (!config_.name.empty()) return config_.name;
  return config_.side == EncoderSide::Human ? "human encoders" : "robot encoders";
}

void SerialEncoderSource::start() {
  if (thread_) return;
  stop_requested_.store(false);
  {
    std::lock_guard lock(mutex_);
    stats_.state = SerialLinkState::Connecting;
    status_ = {StatusLevel::Warning, "connecting"};
  }
  thread_.reset(QThread::create([this] {
    Worker worker(*this);
    worker.run();
  }));
  thread_->start();
}

void SerialEncoderSource::stop() {
  if (!thread_) return;
  {
    std::lock_guard lock(mutex_);
    stop_requested_.store(true);
  }
  wake_.notify_all();
  thread_->wait();
  thread_.reset();
}

DeviceStatus SerialEncoderSource::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

SerialEncoderStats SerialEncoderSource::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void SerialEncoderSource::publish(const SerialEncoderStats& stats, DeviceStatus status) {
  std::lock_guard lock(mutex_);
  stats_ = stats;
  status_ = std::move(status);
}

bool SerialEncoderSource::wait_unless_stopped(int duration_ms) {
  std::unique_lock lock(mutex_);
  return !wake_.wait_for(lock, std::chrono::milliseconds(duration_ms),
                         [this] { return stop_requested_.load(); });
}

}  // namespace seedumi
