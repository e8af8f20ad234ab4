#pragma once
// The replay policy's source for an episode (replay:UID): what EpisodeSampler
// reads as its state and its hand commands, by the episode's kind. A
// teleoperation, robot replay or rollout has its robot_commands; a human demo
// has none (nobody commanded a hand), so its commands are a mapping run over
// its human_encoders, one command per reading, on the episode's clock: the
// export's P-/P+ actions (app/pipelines/export), with a teleop mapper (the
// catalog's learned mapping, or the sim's ideal inverse as a labelled debug
// choice).
#include <filesystem>

#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/export/episode_samples.hpp"

namespace seedumi {

// FormatError naming the file when it has no human_encoders or the mapping gives no command.
CommandStream mapped_human_commands(const std::filesystem::path& episode_file,
                                    TeleopMapper& mapper);

// `mapper` is used (and needed) only for a human demo: ConfigError naming the episode when it is
// a human demo and `mapper` is null.
SamplerConfig replay_sampler_config(const std::filesystem::path& folder, EpisodeKind kind,
                                    const SampleOptions& sample, TeleopMapper* mapper);

}  // namespace seedumi
