#pragma once
// D_map of paper §4 (M.2) from a human episode and its robot replay: per human sample,
//   e_h  human encoders (20)              h_h  human history features (20 (K + 2), with the
//                                              ContactOnset memory 20 (K + 5))
//   q_r  robot command in effect (20)     e_r  robot encoders (20)
//   h_r  robot history features (20 (K + 2)), built on the robot's own encoder stream,
// the robot rows picked on one clock. Both clocks start at the source's first human_encoders
// sample: the human's on that sample, the replay's on its `replay_origin_host_ns` (header extra,
// written by paired_replay_catalog.cpp at the same instant of the replay).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/history.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

// One 20-wide stream on a clock relative to its episode's origin; times strictly increase.
struct TimedJointStream {
  std::vector<TimeNs> t_rel_ns;
  std::vector<JointVector> value_rad;
  TimeNs origin_host_ns = 0;
  std::size_t dropped_out_of_order = 0;  // repeated or backward stamps, left out
};

// An encoder stream of an episode file; channels flagged in error_flags become NaN (the history
// holds them). origin: the stream's first sample when nullopt. FormatError naming the file when
// the stream is missing or has fewer than `min_rows` rows.
TimedJointStream read_encoder_stream(const std::filesystem::path& episode_file,
                                     const std::string& stream,
                                     std::optional<TimeNs> origin_host_ns = std::nullopt,
                                     std::size_t min_rows = 2);

// The robot_commands stream of an episode file on the clock of `origin_host_ns`. FormatError
// naming the file when it has no robot_commands rows.
TimedJointStream read_command_stream(const std::filesystem::path& episode_file,
                                     TimeNs origin_host_ns);

enum class AlignmentRule : std::uint8_t {
  Previous = 0,  // the last robot row at or before the human sample (causal, the default)
  Nearest,       // the robot row closest in time (ties: the earlier)
};

struct PairingOptions {
  std::size_t history_length_k = 4;
  HistoryMemory history_memory = HistoryMemory::Off;  // h_h and h_r carry its segments too
  AlignmentRule rule = AlignmentRule::Previous;
  // A human sample whose robot row is further than this away is left out (no robot data there:
  // before the first robot sample, after a cancelled replay's last one, in a gap).
  TimeNs max_offset_ns = 5 * kNsPerMs;
};

struct PairedDataset {
  std::size_t history_length_k = 0;
  std::vector<double> t_s;  // per row: the human sample's time on the shared clock
  learn::Matrix e_h, h_h, q_r, e_r, h_r;
  std::size_t skipped_rows = 0;  // human samples without robot rows within max_offset_ns
  std::size_t rows() const { return t_s.size(); }
};

// From streams already on the shared clock. ConfigError for K = 0 or empty streams.
PairedDataset pair_streams(const TimedJointStream& human_encoders,
                           const TimedJointStream& robot_commands,
                           const TimedJointStream& robot_encoders, const PairingOptions& options);

// From the two episode files. FormatError when the replay has no replay_origin_host_ns (not a
// paired replay) or its robot streams are missing; ConfigError when the replay's
// source_episode_uid is not the human episode's uid.
PairedDataset build_paired_dataset(const std::filesystem::path& human_episode_file,
                                   const std::filesystem::path& replay_episode_file,
                                   const PairingOptions& options = {});

}  // namespace seedumi
