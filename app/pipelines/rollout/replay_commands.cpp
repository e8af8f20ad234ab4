#include "app/pipelines/rollout/replay_commands.hpp"

#include "app/pipelines/export/mapped_commands.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {

CommandStream mapped_human_commands(const std::filesystem::path& episode_file,
                                    TeleopMapper& mapper) {
  return mapped_commands(episode_file, mapper, mapper.uid());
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
