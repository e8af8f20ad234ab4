#pragma once
// A human demo's hand commands under a mapping: the mapping over the human encoders and their
// history, one command per reading, on the episode's clock (host time since its start anchor),
// as paired replay streams it. The P-/P+ export's actions and the replay policy's (replay:UID of
// a human demo) both come from here, so a replayed demo commands what its exported samples say.
// `Mapping`: reset() and command(EncoderReading) -> std::optional<JointVector> (the export's
// ReplayMapping, the teleop loop's TeleopMapper).
#include <filesystem>
#include <optional>
#include <string>

#include "app/pipelines/calibration/paired_dataset.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/export/episode_samples.hpp"

namespace seedumi {

// FormatError naming the file (and `mapping_name`) when the mapping gives no command at all.
template <typename Mapping>
CommandStream mapped_commands(const std::filesystem::path& episode_file, Mapping& mapping,
                              const std::string& mapping_name) {
  TimeNs origin = 0;
  {
    const EpisodeReader r = EpisodeReader::open(episode_file);
    origin = r.header().header.start_anchor.monotonic_ns;
  }
  const TimedJointStream human = read_encoder_stream(episode_file, "human_encoders", origin);
  mapping.reset();
  CommandStream out;
  std::optional<JointVector> last;
  for (std::size_t i = 0; i < human.t_rel_ns.size(); ++i) {
    const auto q =
        mapping.command({static_cast<double>(human.t_rel_ns[i]) * 1e-9, human.value_rad[i]});
    if (q) last = q;
    if (!last) continue;  // nothing valid yet: the first command starts the stream
    out.t_ns.push_back(human.t_rel_ns[i]);
    out.position_rad.push_back(*last);
  }
  if (out.t_ns.empty())
    throw FormatError(episode_file.string() + ": mapping " + mapping_name +
                      " gives no command for any human_encoders sample");
  return out;
}

}  // namespace seedumi
