#pragma once
// Per-stream health table: rate against nominal, counts, drops with their
// share, queue fill and age of the last sample. A row turns amber or red with
// its level (above 1 % / 5 % drops, decided by whoever fills the rows), a
// stream that went quiet says so in words, and a recorder failure shows as a
// banner above the table.
#include <cstdint>
#include <optional>
#include <vector>

#include <QColor>
#include <QWidget>

class QLabel;
class QTableWidget;

namespace seedumi {

enum class HealthRowLevel : std::uint8_t { Ok = 0, Warning, Error };

struct HealthRow {
  QString name;
  double rate_hz = 0.0;
  double nominal_rate_hz = 0.0;  // 0: event-driven, never called stale
  std::uint64_t received = 0;
  std::uint64_t written = 0;
  std::uint64_t dropped = 0;
  double drop_fraction = 0.0;
  std::size_t queue_depth = 0;
  std::size_t queue_capacity = 0;
  std::int64_t last_sample_age_ns = -1;  // -1: nothing received yet
  HealthRowLevel level = HealthRowLevel::Ok;
};

// One latency of the teleoperation loop (docs/TELEOP.md says what each measures).
struct TeleopLatencyFigure {
  std::uint64_t count = 0;
  double p50_ms = 0.0;
  double p99_ms = 0.0;
};

// The teleoperation loop's figures, filled by the studio from the loop's stats.
struct TeleopHealth {
  QString state;                              // "running", "human stream lost", "e-stopped", ...
  QString mapping;                            // uid and kind
  HealthRowLevel level = HealthRowLevel::Ok;  // Warning: stream lost; Error: stopped
  TeleopLatencyFigure sample_to_command;
  TeleopLatencyFigure command_to_response;
  TeleopLatencyFigure studio_added;
  std::uint64_t stream_losses = 0;
  std::uint64_t resumes = 0;
  std::uint64_t guard_clamped = 0;
  std::uint64_t guard_step_limited = 0;
  std::uint64_t guard_holds = 0;
  std::uint64_t guard_faults = 0;
  std::uint64_t guard_estops = 0;
  QString guard_text;  // the guard's own one-line status
};

struct HealthSnapshot {
  bool recording = false;
  QString recorder_error;  // empty while healthy
  std::vector<HealthRow> rows;
  std::optional<TeleopHealth> teleop;  // none: not teleoperating
};

class HealthPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::int64_t kStaleAfterNs = 500'000'000;
  enum Column { Stream = 0, Rate, Received, Written, Dropped, Queue, LastSample, ColumnCount };

  explicit HealthPanel(QWidget* parent = nullptr);

  void setHealth(const HealthSnapshot& health);

  static QColor warningColor() { return QColor(0xff, 0xd0, 0x70); }  // amber
  static QColor errorColor() { return QColor(0xf2, 0x8b, 0x82); }    // red
  static QColor staleColor() { return QColor(0xb7, 0x1c, 0x1c); }    // text of a quiet stream

  // Read back what is shown (tests; also handy for a status bar summary).
  int rowCount() const;
  QString cellText(int row, Column column) const;
  QColor rowBackground(int row) const;  // invalid colour: default background
  QRect rowRect(int row) const;         // in this widget's coordinates
  bool bannerVisible() const;
  QString bannerText() const;
  QString statusText() const;
  bool teleopVisible() const;
  QString teleopText() const;  // plain text of the teleoperation block

 private:
  QLabel* teleop_ = nullptr;
  QLabel* banner_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
};

}  // namespace seedumi
