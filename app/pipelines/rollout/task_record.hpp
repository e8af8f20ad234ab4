#pragma once
// How an episode on a sim task scene records its task, start and verdict, the
// same for a collected demo and a rollout, so the catalog and the events read
// alike whoever held the hand: header extras sim_task, sim_task_file,
// sim_task_seed, sim_task_start (JSON [{body, position_m, yaw_rad}]) and
// sim_task_detector; the verdict as one line for the Label event and the
// catalog note. (app/pipelines/collect writes the same keys in its own copy
// today and could use these.)
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/episode/episode_header.hpp"
#include "drivers/sim/tasks/task_engine.hpp"

namespace seedumi {

nlohmann::json task_start_json(const std::vector<TaskStartPose>& start);

// "detector NAME: success|failure (REASON)".
std::string task_verdict_text(const TaskVerdict& verdict);

void add_task_header(EpisodeHeader& header, const TaskSpec& spec, std::uint64_t task_seed,
                     const std::vector<TaskStartPose>& start, std::string_view detector);

}  // namespace seedumi
