// History memory (HistoryMemory::ContactOnset): Off is M.1 bit for bit; the onset, its time and
// the long difference follow hand-computed traces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/errors.hpp"
#include "core/mapping/history.hpp"

using namespace seedumi;

namespace {
constexpr std::size_t J = kJointCount;

// A jittered 1 kHz trace with a gap and a dropped joint (shared by the test and its golden).
inline std::vector<seedumi::TimedEncoderReading> golden_trace() {
  std::vector<seedumi::TimedEncoderReading> trace;
  double t = 0.0;
  for (int i = 0; i < 400; ++i) {
    t += 0.001 + 0.0002 * std::sin(0.7 * i) + (i == 200 ? 0.01 : 0.0);
    seedumi::TimedEncoderReading r;
    r.t_s = t;
    for (std::size_t j = 0; j < seedumi::kJointCount; ++j)
      r.encoder_rad[j] = 0.3 * std::sin(0.01 * i * static_cast<double>(j + 1)) +
                         0.001 * static_cast<double>((i * 7 + static_cast<int>(j) * 13) % 5);
    if (i >= 100 && i < 103) r.encoder_rad[5] = std::numeric_limits<double>::quiet_NaN();
    trace.push_back(r);
  }
  return trace;
}
// FNV-1a over the bytes of every feature value.
inline std::uint64_t feature_hash(const std::vector<double>& values) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const double v : values) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (const unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  }
  return h;
}

TimedEncoderReading constant(double t_s, double value) {
  TimedEncoderReading r;
  r.t_s = t_s;
  r.encoder_rad.fill(value);
  return r;
}

HistoryConfig memory_config(std::size_t k) {
  HistoryConfig c;
  c.history_length = k;
  c.memory = HistoryMemory::ContactOnset;
  return c;
}
}  // namespace

// The hashes were computed with core/mapping/history.cpp as it was before the memory existed
// (commit 3bb2160), on this trace: Off must leave every stored mapping's features as they were.
TEST(MappingHistoryMemory, OffIsTheM1FeatureSetBitForBit) {
  const struct {
    std::size_t k;
    std::uint64_t hash;
  } golden[] = {{1, 0xac9a772535abebfcULL}, {4, 0x6235de5fcd1485baULL}, {8, 0x47fc8c4bb8d000ecULL}};
  for (const auto& g : golden) {
    HistoryConfig off;
    off.history_length = g.k;
    // The memory's own settings must not reach Off's features.
    off.onset_time_cap_s = 0.25;
    off.long_difference_s = 0.01;
    const HistoryMatrix m = build_history(golden_trace(), off);
    EXPECT_EQ(m.cols, J * (g.k + 3));
    EXPECT_EQ(m.held_values, 3U);
    EXPECT_EQ(feature_hash(m.values), g.hash) << "K=" << g.k;
  }
}

TEST(MappingHistoryMemory, ContactOnsetAppendsThreeSegmentsAfterM1sUnchanged) {
  EXPECT_EQ(HistoryFeatures::feature_count(4, HistoryMemory::Off), 7 * J);
  EXPECT_EQ(HistoryFeatures::feature_count(4, HistoryMemory::ContactOnset), 10 * J);
  const HistoryMatrix off = build_history(golden_trace(), HistoryConfig{.history_length = 4});
  const HistoryMatrix on = build_history(golden_trace(), memory_config(4));
  ASSERT_EQ(on.cols, 10 * J);
  ASSERT_EQ(on.rows, off.rows);
  for (std::size_t r = 0; r < on.rows; ++r)
    for (std::size_t c = 0; c < off.cols; ++c)
      ASSERT_EQ(on.at(r, c), off.at(r, c)) << "row " << r << " col " << c;
  for (double v : on.values) EXPECT_TRUE(std::isfinite(v));
}

// Joint 0 closes, stalls, opens, closes again; the others hold still. Deadband 10 mrad,
// L = 2.5 ms (e_{t-L} is the reading 3 samples back at 1 kHz), time cap 4 ms.
TEST(MappingHistoryMemory, OnsetFollowsAHandComputedCloseStallOpenCloseTrace) {
  HistoryConfig c = memory_config(1);
  c.direction_deadband_rad = 0.01;
  c.long_difference_s = 0.0025;
  c.onset_time_cap_s = 0.004;
  HistoryBuilder b(c);
  const double e[] = {0.0, 0.0, 0.05, 0.10, 0.12, 0.12, 0.08, 0.03, 0.035, 0.06, 0.09};
  // Expected per sample: direction, travel since the closing began, time since it, e_t - e_{t-L}.
  //  0-1: opening, onset = the first reading; 2: +50 mrad turns the bit, onset the low at t = 0;
  //  4-5: stall (the long difference falls while the bit stays closing); 6: -40 mrad opens,
  //  onset kept; 7: a new low (30 mrad at 7 ms); 8: +5 mrad, below the deadband; 9: +30 mrad
  //  closes again from the 7-ms low.
  const double dir[] = {0, 0, 1, 1, 1, 1, 0, 0, 0, 1, 1};
  const double travel[] = {0, 0, 0.05, 0.10, 0.12, 0.12, 0.08, 0.03, 0.035, 0.03, 0.06};
  const double time_s[] = {0, 0.001, 0.002, 0.003, 0.004, 0.004, 0.004, 0.004, 0.004, 0.002, 0.003};
  const double longdiff[] = {0, 0, 0.05, 0.10, 0.12, 0.07, -0.02, -0.09, -0.085, -0.02, 0.06};
  const std::size_t dir_col = 3 * J, travel_col = 4 * J, time_col = 5 * J, long_col = 6 * J;
  for (std::size_t i = 0; i < std::size(e); ++i) {
    TimedEncoderReading r = constant(0.001 * static_cast<double>(i), 0.5);
    r.encoder_rad[0] = e[i];
    const HistoryFeatures& f = b.push(r);
    ASSERT_EQ(f.values.size(), 7 * J);
    EXPECT_EQ(f.values[dir_col], dir[i]) << i;
    EXPECT_NEAR(f.values[travel_col], travel[i], 1e-12) << i;
    EXPECT_NEAR(f.values[time_col], time_s[i], 1e-12) << i;
    EXPECT_NEAR(f.values[long_col], longdiff[i], 1e-12) << i;
    // A joint that never moves: no travel, no long difference, its time since the start capped.
    EXPECT_EQ(f.values[travel_col + 1], 0.0);
    EXPECT_NEAR(f.values[time_col + 1], std::min(0.001 * static_cast<double>(i), 0.004), 1e-12);
    EXPECT_EQ(f.values[long_col + 1], 0.0);
  }
}

TEST(MappingHistoryMemory, ResetForgetsTheOnsetAndTheLongWindow) {
  HistoryBuilder b(memory_config(2));
  std::vector<std::vector<double>> first;
  for (const auto& r : golden_trace()) first.push_back(b.push(r).values);
  b.reset();
  std::size_t i = 0;
  for (const auto& r : golden_trace()) ASSERT_EQ(b.push(r).values, first[i++]) << i;
}

TEST(MappingHistoryMemory, ANonGappedStreamDenserThanTheRingGrowsIt) {
  // 10 kHz for 0.2 s: 1000 readings inside L = 100 ms, more than the ring's 1 kHz room.
  HistoryBuilder b(memory_config(1));
  double last_long = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = 1e-4 * i;
    last_long = b.push(constant(t, 2.0 * t)).values[6 * J];
  }
  // e_t - e_{t-L} of a 2 rad/s ramp: 0.2 rad (t - L falls on a reading up to rounding).
  EXPECT_NEAR(last_long, 0.2, 2.0 * 1e-4 + 1e-9);
}

TEST(MappingHistoryMemory, NamesAndBadSettings) {
  EXPECT_EQ(history_memory_name(HistoryMemory::Off), "off");
  EXPECT_EQ(history_memory_name(HistoryMemory::ContactOnset), "contact-onset");
  EXPECT_EQ(history_memory_from_name("contact-onset"), HistoryMemory::ContactOnset);
  EXPECT_EQ(history_memory_from_name("onset"), std::nullopt);
  HistoryConfig c = memory_config(1);
  c.long_difference_s = 0.0;
  EXPECT_THROW((HistoryBuilder(c)), ConfigError);
  c = memory_config(1);
  c.onset_time_cap_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW((HistoryBuilder(c)), ConfigError);
}
