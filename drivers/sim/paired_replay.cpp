#include "drivers/sim/paired_replay.hpp"

#include <cmath>

namespace seedumi {
namespace {

// The settled part of a hold: its last 70 %, after the closing transient.
bool in_hold_window(double t_s, double hold_start_s, double hold_end_s) {
  return t_s >= hold_start_s + 0.3 * (hold_end_s - hold_start_s) && t_s < hold_end_s;
}

std::pair<double, double> hold_bounds(const std::vector<ReplayStep>& steps) {
  double start = -1.0;
  double end = -1.0;
  for (const auto& s : steps) {
    if (s.phase == MotionPhase::Hold) {
      if (start < 0) start = s.t_s;
      end = s.t_s;
    }
  }
  return {start, end};
}

JointVector apply_mapping(const SimRobot& robot, const JointVector& encoder_rad,
                          ReplayMapping mapping) {
  return mapping == ReplayMapping::RobotUnitInverse ? robot.exo().static_inverse(encoder_rad)
                                                    : ExoskeletonUnit::nominal_inverse(encoder_rad);
}

}  // namespace

PairedEpisode paired_replay(SimHuman& human, SimRobot& robot, const GraspIntent& intent,
                            SimObject object, std::uint64_t seed, ReplayMapping mapping) {
  PairedEpisode episode;
  episode.object = object;
  // The human demonstration first, then the robot replays it (calibration order).
  const HumanTrace trace = human.run(intent, object, seed);
  episode.grasp = trace.draw.type;  // Randomised intents draw it
  if (trace.samples.empty()) return episode;
  robot.set_object(object, apply_mapping(robot, trace.samples.front().encoder_rad, mapping));
  robot.hand().set_approach(trace.draw.approach);
  episode.steps.reserve(trace.samples.size());
  for (const auto& h : trace.samples) {
    ReplayStep s;
    s.t_s = h.t_s;
    s.phase = h.phase;
    s.human_encoder_rad = h.encoder_rad;
    s.human_position_rad = h.position_rad;
    s.human_effort_nm = h.effort_nm;
    s.human_joint_loaded = h.contact.joint_loaded;
    s.human_contact = h.contact.any();
    s.command_rad = apply_mapping(robot, h.encoder_rad, mapping);
    const RobotStep& r = robot.step(s.command_rad);
    s.robot_encoder_rad = r.encoder_rad;
    s.robot_position_rad = r.position_rad;
    s.robot_effort_nm = r.effort_nm;
    s.robot_effort_limited = r.effort_limited;
    s.robot_joint_loaded = r.contact.joint_loaded;
    s.robot_contact = r.contact.any();
    episode.steps.push_back(s);
  }
  return episode;
}

DiscrepancyStats discrepancy(const PairedEpisode& episode) {
  DiscrepancyStats stats;
  stats.object = episode.object;
  const auto closing = closing_joints(episode.grasp);
  const auto [hold_start, hold_end] = hold_bounds(episode.steps);
  JointVector sum{};
  std::array<std::size_t, kJointCount> capped{};
  std::size_t window = 0;
  std::size_t contact = 0;
  double sq = 0.0;
  std::size_t sq_n = 0;
  for (const auto& s : episode.steps) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (!closing[j]) continue;
      const double d = s.robot_encoder_rad[j] - s.human_encoder_rad[j];
      sq += d * d;
      ++sq_n;
    }
    if (!in_hold_window(s.t_s, hold_start, hold_end)) continue;
    ++window;
    if (s.human_contact) ++contact;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      sum[j] += std::abs(s.robot_encoder_rad[j] - s.human_encoder_rad[j]);
      if (s.robot_effort_limited[j]) ++capped[j];
    }
  }
  if (window == 0) return stats;
  double total = 0.0;
  std::size_t joints = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    stats.per_joint_hold_mean_rad[j] = sum[j] / static_cast<double>(window);
    if (2 * capped[j] > window) ++stats.effort_capped_joints;
    if (!closing[j]) continue;
    total += stats.per_joint_hold_mean_rad[j];
    ++joints;
    stats.hold_max_joint_rad = std::max(stats.hold_max_joint_rad, stats.per_joint_hold_mean_rad[j]);
  }
  stats.hold_mean_abs_rad = joints ? total / static_cast<double>(joints) : 0.0;
  stats.episode_rms_rad = sq_n ? std::sqrt(sq / static_cast<double>(sq_n)) : 0.0;
  stats.human_contact_fraction = static_cast<double>(contact) / static_cast<double>(window);
  return stats;
}

DeflectionResult command_deflection(SimRobot& robot, SimObject object, double squeeze,
                                    std::uint64_t seed) {
  DeflectionResult result;
  result.object = object;
  result.squeeze = squeeze;
  GraspIntent intent = default_intent(object);
  intent.squeeze = squeeze;
  const MotionPlan plan = MotionPlan::grasp(intent, seed);
  const auto closing = closing_joints(intent.type);
  double hold_start = 0.0;
  double hold_end = 0.0;
  for (std::size_t i = 0; i < plan.phases().size(); ++i) {
    if (plan.phases()[i].second != MotionPhase::Hold) continue;
    hold_start = plan.phases()[i].first;
    hold_end = i + 1 < plan.phases().size() ? plan.phases()[i + 1].first : plan.duration_s();
  }
  const double dt = robot.hand().timestep_s();
  const auto steps = static_cast<std::size_t>(std::ceil(plan.duration_s() / dt));
  result.simulated_s = 2.0 * static_cast<double>(steps) * dt;
  // Free space first, recording the encoder trace to compare against.
  std::vector<JointVector> free_encoder(steps);
  JointVector free_sum{};
  JointVector contact_sum{};
  std::array<std::size_t, kJointCount> capped{};
  std::array<std::size_t, kJointCount> loaded{};
  double shift = 0.0;
  double torque = 0.0;
  std::size_t window = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const bool free_pass = pass == 0;
    robot.set_object(free_pass ? SimObject::FreeSpace : object, plan.start_posture());
    for (std::size_t i = 0; i < steps; ++i) {
      const double t = static_cast<double>(i + 1) * dt;
      const JointVector command = plan.target(t, MotionPlan::Tremor::Off);
      const RobotStep& r = robot.step(command);
      if (free_pass) free_encoder[i] = r.encoder_rad;
      if (!in_hold_window(t, hold_start, hold_end)) continue;
      if (!free_pass) ++window;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (!closing[j]) continue;
        const double deflection = std::abs(command[j] - r.position_rad[j]);
        if (free_pass) {
          free_sum[j] += deflection;
          continue;
        }
        contact_sum[j] += deflection;
        shift += std::abs(r.encoder_rad[j] - free_encoder[i][j]);
        torque += std::abs(r.contact.external_torque_nm[j]);
        if (r.effort_limited[j]) ++capped[j];
        if (r.contact.joint_loaded[j]) ++loaded[j];
      }
    }
  }
  if (window == 0) return result;
  std::size_t joints = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!closing[j]) continue;
    ++joints;
    const double w = static_cast<double>(window);
    result.free_mean_rad += free_sum[j] / w;
    result.contact_mean_rad += contact_sum[j] / w;
    result.contact_max_joint_rad = std::max(result.contact_max_joint_rad, contact_sum[j] / w);
    if (2 * capped[j] > window) ++result.effort_capped_joints;
    if (2 * loaded[j] > window) ++result.loaded_joints;
  }
  const double n = static_cast<double>(joints);
  result.free_mean_rad /= n;
  result.contact_mean_rad /= n;
  result.encoder_shift_rad = shift / (n * static_cast<double>(window));
  result.mean_contact_torque_nm = torque / (n * static_cast<double>(window));
  return result;
}

}  // namespace seedumi
