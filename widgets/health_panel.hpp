#pragma once
// Per-stream health table: rate against nominal, counts, drops with their
// share, queue fill and age of the last sample. A row turns amber or red with
// its level (above 1 % / 5 % drops, decided by whoever fills the rows), a
// stream that went quiet says so in words, and a recorder failure shows as a
// banner above the table.
#include <cstdint>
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

struct HealthSnapshot {
  bool recording = false;
  QString recorder_error;  // empty while healthy
  std::vector<HealthRow> rows;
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

 private:
  QLabel* banner_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
};

}  // namespace seedumi
