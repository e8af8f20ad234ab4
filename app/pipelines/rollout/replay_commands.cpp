#include "app/pipelines/rollout/replay_commands.hpp"

#include "app/pipelines/calibration/paired_dataset.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

CommandStream mapped_human_commands(const std::filesystem::path& episode_file,
                                    TeleopMapper& mapper) {
  TimeNs origin = 0;
  {
    const EpisodeReader r = EpisodeReader::open(episode_file);
    origin = r.header().header.start_anchor.monotonic_ns;
  }
  const TimedJointStream human = read_encoder_stream(episode_file, "human_encoders", origin);
  mapper.reset();
  CommandStream out;
  std::optional<JointVector> last;
  for (std::size_t i = 0; i < human.t_rel_ns.size(); ++i) {
    const auto q =
        mapper.command({static_cast<double>(human.t_rel_ns[i]) * 1e-9, human.value_rad[i]});
    if (q) last = q;
    if (!last) continue;  // nothing valid yet: the first command starts the stream
    out.t_ns.push_back(human.t_rel_ns[i]);
    out.position_rad.push_back(*last);
  }
  if (out.t_ns.empty())
    throw FormatError(episode_file.string() + ": mapping " + mapper.uid() +
                      " gives no command for any human_encoders sample");
  return out;
}

SamplerConfig replay_sampler_config(const std::filesystem::path& folder, EpisodeKind kind,
                                    const SampleOptions& sample, TeleopMapper* mapper) {
  SamplerConfig c;
  c.sample = sample;
  if (kind != EpisodeKind::HumanDemo) {
    c.state_source = EncoderSide::Robot;
    c.command_source = CommandSource::RecordedRobotCommands;
    return c;
  }
  if (!mapper)
    throw ConfigError(folder.filename().string() +
                      " is a human demo: it has no robot_commands, so its replay needs a mapping "
                      "(--mapping UID of the catalog, or --mapping sim-ideal-debug)");
  c.state_source = EncoderSide::Human;
  c.command_source = CommandSource::External;
  c.external_commands = mapped_human_commands(folder / kEpisodeFile, *mapper);
  return c;
}

}  // namespace seedumi
