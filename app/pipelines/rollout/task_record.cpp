#include "app/pipelines/rollout/task_record.hpp"

namespace seedumi {

nlohmann::json task_start_json(const std::vector<TaskStartPose>& start) {
  nlohmann::json poses = nlohmann::json::array();
  for (const TaskStartPose& p : start)
    poses.push_back({{"body", p.body}, {"position_m", p.position_m}, {"yaw_rad", p.yaw_rad}});
  return poses;
}

std::string task_verdict_text(const TaskVerdict& v) {
  return "detector " + v.detector + ": " + std::string(task_outcome_name(v.outcome)) + " (" +
         v.reason + ")";
}

void add_task_header(EpisodeHeader& h, const TaskSpec& spec, std::uint64_t task_seed,
                     const std::vector<TaskStartPose>& start, std::string_view detector) {
  h.extra["sim_task"] = spec.name;
  h.extra["sim_task_file"] = spec.file.filename().string();
  h.extra["sim_task_seed"] = std::to_string(task_seed);
  h.extra["sim_task_start"] = task_start_json(start).dump();
  h.extra["sim_task_detector"] = std::string(detector);
}

}  // namespace seedumi
