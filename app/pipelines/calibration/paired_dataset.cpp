#include "app/pipelines/calibration/paired_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/mapping/history.hpp"

namespace seedumi {
namespace {

// Appends a sample unless its time does not move forward (the history needs strict increase).
void push_sample(TimedJointStream& s, TimeNs t_rel_ns, const JointVector& v) {
  if (!s.t_rel_ns.empty() && t_rel_ns <= s.t_rel_ns.back()) {
    ++s.dropped_out_of_order;
    return;
  }
  s.t_rel_ns.push_back(t_rel_ns);
  s.value_rad.push_back(v);
}

std::size_t stream_rows(const EpisodeReader& reader, const std::string& stream,
                        std::size_t min_rows) {
  if (!reader.has_stream(stream))
    throw FormatError(reader.file().string() + ": no " + stream + " stream");
  const std::size_t rows = reader.stream(stream).rows;
  if (rows < min_rows)
    throw FormatError(reader.file().string() + ": " + stream + " has " + std::to_string(rows) +
                      " rows; at least " + std::to_string(min_rows) + " are needed");
  return rows;
}

TimedJointStream encoders_of(const EpisodeReader& reader, const std::string& stream,
                             std::optional<TimeNs> origin_host_ns, std::size_t min_rows) {
  const std::size_t rows = stream_rows(reader, stream, min_rows);
  const std::vector<EncoderSample> samples = reader.read_encoders(stream, 0, rows);
  TimedJointStream s;
  s.origin_host_ns =
      origin_host_ns ? *origin_host_ns : (samples.empty() ? 0 : samples.front().t.host_ns);
  for (const EncoderSample& e : samples) {
    JointVector v = e.angle_rad;
    for (std::size_t j = 0; j < kJointCount; ++j)
      if ((e.error_flags >> j) & 1U) v[j] = std::numeric_limits<double>::quiet_NaN();
    push_sample(s, e.t.host_ns - s.origin_host_ns, v);
  }
  return s;
}

TimedJointStream commands_of(const EpisodeReader& reader, TimeNs origin_host_ns) {
  const std::size_t rows = stream_rows(reader, "robot_commands", 1);
  TimedJointStream s;
  s.origin_host_ns = origin_host_ns;
  for (const JointCommandSample& c : reader.read_commands("robot_commands", 0, rows))
    push_sample(s, c.t.host_ns - origin_host_ns, c.position_rad);
  return s;
}

// Index of the row of `t` (sorted) paired with `at` under the rule; nullopt when none is within
// max_offset.
std::optional<std::size_t> aligned_row(const std::vector<TimeNs>& t, TimeNs at,
                                       const PairingOptions& o) {
  if (t.empty()) return std::nullopt;
  // First row later than `at`.
  const auto later = std::upper_bound(t.begin(), t.end(), at);
  std::optional<std::size_t> pick;
  if (later != t.begin()) pick = static_cast<std::size_t>(later - t.begin()) - 1;
  if (o.rule == AlignmentRule::Nearest && later != t.end()) {
    const auto after = static_cast<std::size_t>(later - t.begin());
    if (!pick || t[after] - at < at - t[*pick]) pick = after;
  }
  if (!pick) return std::nullopt;
  const TimeNs offset = t[*pick] > at ? t[*pick] - at : at - t[*pick];
  if (offset > o.max_offset_ns) return std::nullopt;
  return pick;
}

HistoryMatrix history_of(const TimedJointStream& s, std::size_t k, HistoryMemory memory) {
  std::vector<TimedEncoderReading> trace(s.t_rel_ns.size());
  for (std::size_t i = 0; i < trace.size(); ++i)
    trace[i] = {static_cast<double>(s.t_rel_ns[i]) * 1e-9, s.value_rad[i]};
  HistoryConfig config;
  config.history_length = k;
  config.memory = memory;
  return build_history(trace, config);
}

void append(learn::Matrix& m, const double* values, std::size_t count) {
  m.cols = count;
  for (std::size_t i = 0; i < count; ++i) m.data.push_back(static_cast<float>(values[i]));
  ++m.rows;
}

}  // namespace

TimedJointStream read_command_stream(const std::filesystem::path& episode_file,
                                     TimeNs origin_host_ns) {
  return commands_of(EpisodeReader::open(episode_file), origin_host_ns);
}

TimedJointStream read_encoder_stream(const std::filesystem::path& episode_file,
                                     const std::string& stream,
                                     std::optional<TimeNs> origin_host_ns, std::size_t min_rows) {
  const EpisodeReader reader = EpisodeReader::open(episode_file);
  return encoders_of(reader, stream, origin_host_ns, min_rows);
}

PairedDataset pair_streams(const TimedJointStream& human, const TimedJointStream& commands,
                           const TimedJointStream& robot, const PairingOptions& o) {
  if (o.history_length_k == 0) throw ConfigError("paired dataset: K must be >= 1");
  if (human.t_rel_ns.empty() || commands.t_rel_ns.empty() || robot.t_rel_ns.empty())
    throw ConfigError("paired dataset: a stream is empty (human " +
                      std::to_string(human.t_rel_ns.size()) + ", commands " +
                      std::to_string(commands.t_rel_ns.size()) + ", robot encoders " +
                      std::to_string(robot.t_rel_ns.size()) + " rows)");
  const HistoryMatrix hh = history_of(human, o.history_length_k, o.history_memory);
  const HistoryMatrix hr = history_of(robot, o.history_length_k, o.history_memory);
  PairedDataset d;
  d.history_length_k = o.history_length_k;
  const std::size_t h_cols = hh.cols - kJointCount;
  for (std::size_t i = 0; i < human.t_rel_ns.size(); ++i) {
    const TimeNs t = human.t_rel_ns[i];
    const auto c = aligned_row(commands.t_rel_ns, t, o);
    const auto r = aligned_row(robot.t_rel_ns, t, o);
    if (!c || !r) {
      ++d.skipped_rows;
      continue;
    }
    d.t_s.push_back(static_cast<double>(t) * 1e-9);
    // e from the history rows: a missing channel appears as its held value, as f sees it.
    append(d.e_h, &hh.values[i * hh.cols], kJointCount);
    append(d.h_h, &hh.values[i * hh.cols + kJointCount], h_cols);
    append(d.q_r, commands.value_rad[*c].data(), kJointCount);
    append(d.e_r, &hr.values[*r * hr.cols], kJointCount);
    append(d.h_r, &hr.values[*r * hr.cols + kJointCount], h_cols);
  }
  return d;
}

PairedDataset build_paired_dataset(const std::filesystem::path& human_file,
                                   const std::filesystem::path& replay_file,
                                   const PairingOptions& o) {
  const EpisodeReader human = EpisodeReader::open(human_file);
  const EpisodeReader replay = EpisodeReader::open(replay_file);
  const auto& extra = replay.header().header.extra;
  const auto origin = extra.find("replay_origin_host_ns");
  if (origin == extra.end())
    throw FormatError(replay_file.string() +
                      ": no replay_origin_host_ns in /extra; not a paired replay recorded by "
                      "replay_human_episodes");
  const auto source = extra.find("source_episode_uid");
  const std::string& human_uid = human.header().header.episode_uid;
  if (source == extra.end() || source->second != human_uid)
    throw ConfigError(replay_file.string() + " replays episode '" +
                      (source == extra.end() ? std::string("?") : source->second) + "', not '" +
                      human_uid + "' (" + human_file.string() + ")");
  TimeNs origin_ns = 0;
  try {
    origin_ns = std::stoll(origin->second);
  } catch (const std::exception&) {
    throw FormatError(replay_file.string() + ": replay_origin_host_ns '" + origin->second +
                      "' is not an integer");
  }
  const TimedJointStream e_h = encoders_of(human, "human_encoders", std::nullopt, 2);
  const TimedJointStream q_r = commands_of(replay, origin_ns);
  const TimedJointStream e_r = encoders_of(replay, "robot_encoders", origin_ns, 1);
  return pair_streams(e_h, q_r, e_r, o);
}

}  // namespace seedumi
