#pragma once
// History features h_t for the encoder-to-command mapping (paper §4, M.1):
// the previous K encoder readings, finite-difference encoder velocities and a
// per-joint opening/closing direction bit. The feature vector of one sample is
// e_t ⊕ h_t, laid out as
//   [ e_t (20) | e_{t-1} .. e_{t-K} (20 K) | de/dt (20) | direction (20) ]
// so HistoryFeatures::feature_count(K) = 20 (K + 3). With HistoryMemory::ContactOnset three
// longer-memory segments follow (docs/LEARNING.md "Longer memory"), 20 (K + 6) in all:
//   [ ... | onset travel (20) | onset time (20) | long difference (20) ]
//  - onset travel e_t - e_onset: e_onset is the lowest reading before the direction bit last
//    turned to closing, i.e. where the current closing began (the first reading until then);
//  - onset time t - t_onset in s, capped at `onset_time_cap_s`;
//  - long difference e_t - e_{t-L}, L = `long_difference_s`: e_{t-L} is the newest reading at
//    or before t - L (the oldest one while the stream is younger than L), so a velocity stall
//    under contact shows over L rather than the 1-ms velocity's noise.
//
// Defined behaviour on imperfect streams:
//  - rate jitter: velocities divide by the real time between samples;
//  - a missing joint value (NaN/Inf) holds that joint's last valid reading and
//    sets its `held` flag (velocity 0 for a held joint, direction unchanged);
//  - a time gap longer than `gap_threshold_s` sets `gap`; the velocity is then
//    the mean slope over the gap (no resampling) and the history slots are the
//    previous samples received, not a regular grid;
//  - before K samples have been seen the missing slots repeat the oldest
//    sample and `warm` is false;
//  - a sample whose time does not strictly increase throws FormatError.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"

namespace seedumi {

// Which features beyond M.1's short history a mapping sees. Off is exactly the M.1 layout (every
// mapping stored before the memory existed); ContactOnset adds the three segments above.
enum class HistoryMemory : std::uint8_t { Off = 0, ContactOnset };
// "off", "contact-onset".
std::string history_memory_name(HistoryMemory memory);
std::optional<HistoryMemory> history_memory_from_name(std::string_view name);

// The input segments a memory adds after the direction bits, in order, 20 wide each (the names
// the model's metadata input_layout carries).
inline constexpr std::array<const char*, 3> kContactOnsetSegments{"onset_travel", "onset_time_s",
                                                                  "long_difference"};

struct HistoryConfig {
  std::size_t history_length = 4;         // K
  double direction_deadband_rad = 0.002;  // reversal needed to flip the bit (above noise + LSB)
  double gap_threshold_s = 0.0035;        // > 3.5 ms between samples at 1 kHz: a gap
  HistoryMemory memory = HistoryMemory::Off;
  double onset_time_cap_s = 1.0;   // ContactOnset: longer than an approach and its squeeze
  double long_difference_s = 0.1;  // ContactOnset: L, about the approach-to-stall time scale
  void validate() const;           // ConfigError naming the field
};

struct TimedEncoderReading {
  double t_s = 0.0;
  JointVector encoder_rad{};
};

struct HistoryFeatures {
  static constexpr std::size_t feature_count(std::size_t history_length) {
    return kJointCount * (history_length + 3);
  }
  static constexpr std::size_t feature_count(std::size_t history_length, HistoryMemory memory) {
    return feature_count(history_length) +
           (memory == HistoryMemory::ContactOnset ? kJointCount * kContactOnsetSegments.size() : 0);
  }
  std::vector<double> values;            // e_t ⊕ h_t, layout above
  std::array<bool, kJointCount> held{};  // joint value missing: last valid value held
  bool gap = false;                      // time since the previous sample > threshold
  bool warm = false;                     // K previous samples were available
};

// Direction indicator with a hysteresis deadband: the bit flips only after the
// reading has moved `deadband` back from its latest extremum, so noise and
// quantisation below the deadband never flip it. 1 = closing (increasing).
class DirectionTracker {
 public:
  DirectionTracker() = default;
  explicit DirectionTracker(double deadband_rad) : deadband_rad_(deadband_rad) {}
  bool update(double value_rad);  // returns the current state (true = closing)
  bool closing() const { return closing_; }
  void reset() {
    started_ = false;
    closing_ = false;
  }

 private:
  double deadband_rad_ = 0.002;
  bool started_ = false;
  bool closing_ = false;
  double extremum_rad_ = 0.0;
};

// Streaming: push one reading, get its feature vector.
class HistoryBuilder {
 public:
  explicit HistoryBuilder(HistoryConfig config = {});
  const HistoryFeatures& push(const TimedEncoderReading& reading);
  void reset();
  const HistoryConfig& config() const { return config_; }
  std::size_t feature_count() const {
    return HistoryFeatures::feature_count(config_.history_length, config_.memory);
  }

 private:
  void push_memory(double t_s, const JointVector& e, const double* dir, double* out);
  // One joint's closing onset: where the current closing began, and the lowest reading since the
  // bit last turned to opening (the next onset, should the bit turn to closing).
  struct Onset {
    double onset_rad = 0.0, onset_t_s = 0.0;
    double low_rad = 0.0, low_t_s = 0.0;
    bool was_closing = false;
  };
  struct TimedRow {
    double t_s = 0.0;
    JointVector e{};
  };
  HistoryConfig config_;
  std::array<Onset, kJointCount> onset_{};
  // Readings of the last L s (ring, oldest at long_head_); grows only while it is shorter than L.
  std::vector<TimedRow> long_;
  std::size_t long_head_ = 0;
  std::size_t long_size_ = 0;
  std::vector<JointVector> past_;  // ring of the last K readings, newest at past_head_
  std::size_t past_size_ = 0;
  std::size_t past_head_ = 0;
  bool has_previous_ = false;
  double previous_t_s_ = 0.0;
  JointVector previous_rad_{};
  std::array<DirectionTracker, kJointCount> direction_{};
  HistoryFeatures out_;
};

// Batch over a whole trace: one row per sample, row-major.
struct HistoryMatrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> values;   // rows x cols
  std::vector<bool> gap;        // per row
  std::vector<bool> warm;       // per row
  std::size_t held_values = 0;  // joint values filled by hold-last
  double at(std::size_t row, std::size_t col) const { return values[row * cols + col]; }
};
HistoryMatrix build_history(std::span<const TimedEncoderReading> trace,
                            const HistoryConfig& config = {});

}  // namespace seedumi
