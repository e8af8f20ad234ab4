#include "core/review/paced_feed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 0 open .. 1 closed, smooth, one grasp per period.
double closure(double t_s, double period_s) {
  const double phase = std::fmod(t_s, period_s) / period_s;
  return 0.5 - 0.5 * std::cos(2.0 * kPi * phase);
}

void wait_for_room(const StreamHub& hub, StreamKind kind) {
  for (;;) {
    const auto rec = hub.recorder();
    if (!rec) throw ConfigError("paced feed: the recorder was detached while feeding");
    const auto c = rec->counters(kind);
    if (!rec->failure().empty()) throw IoError("paced feed: recorder failed: " + rec->failure());
    if (c.queue_capacity == 0 || c.queue_depth * 2 < c.queue_capacity) return;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

}  // namespace

JointVector paced_human_angles(double t_s, double grasp_period_s) {
  const HandLayout& hand = HandLayout::wuji();
  const double c = closure(t_s, grasp_period_s);
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& lim = hand.joint(j).limits;
    // Each joint closes a little later than the previous one, so traces differ.
    const double cj = closure(t_s + 0.03 * double(j), grasp_period_s);
    q[j] = lim.lower_rad + (lim.upper_rad - lim.lower_rad) * (0.1 + 0.7 * (0.5 * c + 0.5 * cj));
  }
  return q;
}

JointVector paced_robot_angles(double t_s, double grasp_period_s) {
  const HandLayout& hand = HandLayout::wuji();
  JointVector q = paced_human_angles(t_s, grasp_period_s);
  const double contact =
      std::max(0.0, closure(t_s, grasp_period_s) - 0.6) / 0.4;  // 0..1 when closed
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto& lim = hand.joint(j).limits;
    q[j] -= 0.15 * contact * (q[j] - lim.lower_rad);  // under contact the robot closes less
  }
  return q;
}

void feed_paced_episode(StreamHub& hub, TimeNs start_host_ns, const PacedFeedSpec& spec,
                        const std::function<bool(double)>& progress) {
  if (!hub.recorder()) throw ConfigError("paced feed: no recorder is attached to the hub");
  if (spec.duration_ns <= 0 || spec.encoder_rate_hz <= 0.0 || spec.pose_rate_hz <= 0.0 ||
      spec.camera_fps < 0.0 || (spec.camera_fps > 0.0 && (spec.width <= 0 || spec.height <= 0))) {
    throw ConfigError(
        "paced feed: duration and rates must be > 0 (camera_fps >= 0, frame size > 0)");
  }
  const TimeNs enc_step = static_cast<TimeNs>(1e9 / spec.encoder_rate_hz);
  const TimeNs pose_step = static_cast<TimeNs>(1e9 / spec.pose_rate_hz);
  const TimeNs frame_step = spec.camera_fps > 0.0 ? static_cast<TimeNs>(1e9 / spec.camera_fps) : 0;
  TimeNs next_pose = 0;
  TimeNs next_frame = 0;
  std::size_t next_mark = 0;
  std::int64_t frame_index = 0;
  std::uint32_t seq = 0;
  const std::size_t pixels = std::size_t(spec.width) * std::size_t(spec.height) * 3;
  TimeNs next_report = 0;

  for (TimeNs t = 0; t < spec.duration_ns; t += enc_step, ++seq) {
    const double t_s = double(t) * 1e-9;
    const Timestamp stamp{start_host_ns + t, start_host_ns + t};
    if (seq % 1024 == 0) {
      for (StreamKind k : {StreamKind::HumanEncoders, StreamKind::RobotEncoders,
                           StreamKind::RobotCommands, StreamKind::RobotJointState}) {
        wait_for_room(hub, k);
      }
    }
    EncoderSample h;
    h.t = stamp;
    h.seq = seq;
    h.angle_rad = paced_human_angles(t_s, spec.grasp_period_s);
    hub.on_encoders(EncoderSide::Human, h);
    EncoderSample r = h;
    r.angle_rad = paced_robot_angles(t_s, spec.grasp_period_s);
    hub.on_encoders(EncoderSide::Robot, r);
    hub.on_command(JointCommandSample{stamp, h.angle_rad});
    JointStateSample js;
    js.t = stamp;
    js.position_rad = r.angle_rad;
    hub.on_joint_state(js);
    if (t >= next_pose) {
      if (next_pose % (pose_step * 256) == 0) wait_for_room(hub, StreamKind::WristPose);
      PoseSample p;
      p.t = stamp;
      p.position_m = {0.3 + 0.05 * std::sin(t_s), 0.0, 0.2};
      hub.on_pose(p);
      next_pose += pose_step;
    }
    if (frame_step > 0 && t >= next_frame) {
      wait_for_room(hub, StreamKind::Fisheye);
      auto bgr = std::make_shared<std::vector<std::uint8_t>>(pixels, std::uint8_t{128});
      if (spec.painter) spec.painter(bgr->data(), spec.width, spec.height, frame_index, t_s);
      FrameSample f;
      f.t = stamp;
      f.frame_index = static_cast<std::uint64_t>(frame_index++);
      f.width = spec.width;
      f.height = spec.height;
      f.bgr = std::move(bgr);
      hub.on_frame(f);
      next_frame += frame_step;
    }
    if (next_mark < spec.mark_offsets_ns.size() && t >= spec.mark_offsets_ns[next_mark]) {
      hub.on_event(EventSample{stamp, EventKind::Mark, "mark " + std::to_string(next_mark + 1)});
      ++next_mark;
    }
    if (progress && t >= next_report) {
      if (!progress(double(t) / double(spec.duration_ns)))
        throw ConfigError("paced feed: cancelled");
      next_report += 1'000'000'000;
    }
  }
  // Let the writers catch up before the caller stops the episode.
  for (StreamKind k :
       {StreamKind::HumanEncoders, StreamKind::RobotEncoders, StreamKind::RobotCommands,
        StreamKind::RobotJointState, StreamKind::WristPose, StreamKind::Fisheye}) {
    wait_for_room(hub, k);
  }
  if (progress) progress(1.0);
}

}  // namespace seedumi
