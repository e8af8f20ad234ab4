#include "drivers/sim/babbling_runner.hpp"

#include <chrono>
#include <thread>

#include "core/recorder/recorder.hpp"
#include "drivers/sim/mujoco_model.hpp"

namespace seedumi {

std::filesystem::path default_babbling_protocol_path() {
  return default_resources_dir() / "babbling" / "default.json";
}

BabblingRun run_babbling(SimRobot& robot, const BabblingProtocol& protocol,
                         const BabblingRunOptions& options) {
  const BabblingLimits limits = babbling_limits(protocol, options.guard);
  const BabblingTrajectory trajectory = generate_babbling(protocol, limits, options.overrides);
  BabblingRun run;
  run.planned_samples = trajectory.command_rad.size();
  if (trajectory.command_rad.empty())
    throw ConfigError("babbling protocol '" + protocol.name + "': empty trajectory");

  // The guard's command period must cover the 1 kHz protocol rate.
  CommandGuard guard(options.guard);
  robot.set_object(SimObject::FreeSpace, trajectory.command_rad.front());
  const int resets_before = robot.hand().instability_count();
  JointStateSample measured;
  measured.position_rad = robot.hand().positions();
  measured.effort_nm = robot.hand().efforts();
  const ArmResult armed = guard.arm(measured);
  if (armed != ArmResult::Armed) {
    throw ConfigError("babbling: the command guard refused to arm (" +
                      std::string(arm_result_name(armed)) + "): " + guard.last_fault_reason());
  }

  const auto period_ns = static_cast<TimeNs>(1e9 / trajectory.rate_hz);
  const double dt_s = 1.0 / trajectory.rate_hz;
  JointVector applied = measured.position_rad;
  run.samples.reserve(trajectory.command_rad.size());
  for (std::size_t i = 0; i < trajectory.command_rad.size(); ++i) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      run.cancelled = true;
      break;
    }
    const TimeNs now_ns = static_cast<TimeNs>(i + 1) * period_ns;
    guard.submit(trajectory.command_rad[i], now_ns);
    const GuardOutput out = guard.tick(now_ns, measured);
    if (out.action == GuardAction::DisableHand || out.state == GuardState::Faulted) {
      throw Error("babbling: the command guard stopped the run at t = " +
                  std::to_string(static_cast<double>(i) * dt_s) +
                  " s: " + format_guard_status(guard.status()));
    }
    if (out.send()) applied = out.command_rad;
    const RobotStep& step = robot.step(applied);
    measured.t.host_ns = now_ns;
    measured.position_rad = step.position_rad;
    measured.effort_nm = step.effort_nm;

    BabblingSample s;
    s.t_s = static_cast<double>(i + 1) * dt_s;
    s.protocol_command_rad = trajectory.command_rad[i];
    s.command_rad = applied;
    s.encoder_rad = step.encoder_rad;
    s.position_rad = step.position_rad;
    s.effort_nm = step.effort_nm;
    run.samples.push_back(s);
    if (options.progress_every_samples > 0 && (i + 1) % options.progress_every_samples == 0) {
      if (options.progress) options.progress(i + 1, run.planned_samples);
      if (options.latest_sample) options.latest_sample(run.samples.back());
    }
  }
  if (options.progress && !run.cancelled) options.progress(run.samples.size(), run.planned_samples);
  run.guard = guard.status();
  run.physics_resets = robot.hand().instability_count() - resets_before;

  std::vector<JointVector> positions;
  positions.reserve(run.samples.size());
  for (const auto& s : run.samples) positions.push_back(s.position_rad);
  run.coverage = joint_coverage(positions, options.min_joint_range_rad);
  if (options.coverage == CoverageCheck::Require && !run.cancelled) {
    require_all_joints_moved(positions, options.min_joint_range_rad,
                             "babbling protocol '" + protocol.name + "'");
  }
  return run;
}

EpisodeFooter record_babbling_episode(const BabblingRun& run, const std::filesystem::path& folder,
                                      EpisodeHeader header, TimeNs start_host_ns,
                                      const std::atomic<bool>* cancel) {
  if (header.kind.empty()) header.kind = "babbling";
  header.extra.emplace("babbling_samples", std::to_string(run.samples.size()));
  header.extra.emplace("babbling_cancelled", run.cancelled ? "true" : "false");
  RecorderOptions options;
  options.video = VideoMode::Off;
  Recorder recorder(folder, std::move(header), options);
  auto wait_for_room = [&](StreamKind kind) {
    // Half the queue free before the next offer: the writer drains every flush interval.
    while (!recorder.failed()) {
      const auto c = recorder.counters(kind);
      if (c.queue_depth * 2 < c.queue_capacity) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  std::uint32_t seq = 0;
  for (const BabblingSample& s : run.samples) {
    if (cancel && cancel->load(std::memory_order_relaxed)) break;
    if (recorder.failed()) break;
    Timestamp t;
    t.device_ns = static_cast<TimeNs>(std::llround(s.t_s * 1e9));
    t.host_ns = start_host_ns + t.device_ns;
    wait_for_room(StreamKind::RobotEncoders);
    wait_for_room(StreamKind::RobotCommands);
    wait_for_room(StreamKind::RobotJointState);
    EncoderSample e;
    e.t = t;
    e.seq = seq++;
    e.angle_rad = s.encoder_rad;
    recorder.on_encoders(EncoderSide::Robot, e);
    JointCommandSample c;
    c.t = t;
    c.position_rad = s.command_rad;
    recorder.on_command(c);
    JointStateSample j;
    j.t = t;
    j.position_rad = s.position_rad;
    j.effort_nm = s.effort_nm;
    recorder.on_joint_state(j);
  }
  return recorder.stop();
}

}  // namespace seedumi
