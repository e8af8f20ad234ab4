#include "drivers/synthetic/synthetic_source.hpp"

#include "drivers/synthetic/noisy_frame.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace seedumi {
namespace {

constexpr double kPi = 3.14159265358979323846;

void sleep_until_ns(TimeNs deadline_ns) {
  const TimeNs now = monotonic_now_ns();
  if (deadline_ns > now) std::this_thread::sleep_for(std::chrono::nanoseconds(deadline_ns - now));
}

// Grasp closure in [0, 1]: approach, close, hold, release, rest.
double grasp_closure(double phase) {
  if (phase < 0.2) return 0.0;
  if (phase < 0.4) return 0.5 - 0.5 * std::cos((phase - 0.2) / 0.2 * kPi);
  if (phase < 0.7) return 1.0;
  if (phase < 0.9) return 0.5 + 0.5 * std::cos((phase - 0.7) / 0.2 * kPi);
  return 0.0;
}

}  // namespace

SyntheticSource::SyntheticSource(SyntheticSourceConfig config, SampleSink& sink)
    : config_(config), sink_(sink) {}

SyntheticSource::~SyntheticSource() {
  stop();
}

void SyntheticSource::start() {
  if (running_.exchange(true)) return;
  joint_thread_ = std::thread([this] { run_joints(); });
  if (config_.camera_enabled) camera_thread_ = std::thread([this] { run_camera(); });
}

void SyntheticSource::stop() {
  running_.store(false);
  if (joint_thread_.joinable()) joint_thread_.join();
  if (camera_thread_.joinable()) camera_thread_.join();
}

void SyntheticSource::run_joints() {
  const auto& hand = HandLayout::wuji();
  std::mt19937_64 rng(config_.seed);
  std::normal_distribution<double> encoder_noise(0.0, 0.0008);
  std::normal_distribution<double> pose_noise(0.0, 0.0005);
  const TimeNs tick_ns = static_cast<TimeNs>(1e9 / config_.encoder_rate_hz);
  const int pose_every =
      std::max(1, static_cast<int>(config_.encoder_rate_hz / config_.pose_rate_hz));
  const TimeNs t0 = monotonic_now_ns();
  // Where each joint first touches the object, as a fraction of full closure.
  JointVector contact_at{};
  for (std::size_t j = 0; j < kJointCount; ++j) contact_at[j] = 0.55 + 0.03 * double(j % 4);
  JointVector robot_angle = hand.clamp(JointVector{});
  std::uint32_t seq = 0;

  for (std::int64_t tick = 0; running_.load(); ++tick) {
    const TimeNs device_ns = tick * tick_ns;
    sleep_until_ns(t0 + device_ns);
    const double t_s = double(device_ns) * 1e-9;
    const double phase = std::fmod(t_s / config_.grasp_period_s, 1.0);
    const double closure = grasp_closure(phase);

    EncoderSample human;
    EncoderSample robot;
    JointCommandSample command;
    JointStateSample state;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto& lim = hand.joint(j).limits;
      const bool abduction = hand.joint(j).joint_in_finger == 1;
      const double open = 0.0;
      const double closed = abduction ? 0.15 * lim.upper_rad : 0.8 * lim.upper_rad;
      const double tremor = 0.004 * std::sin(2 * kPi * 9.0 * t_s + double(j));
      const double human_angle = open + (closed - open) * closure + tremor;
      command.position_rad[j] = human_angle;
      // Robot servo: first-order lag toward the command; past the contact point
      // the object pushes back and the robot closes less than commanded.
      const double contact_angle = open + (closed - open) * contact_at[j];
      double target = human_angle;
      if (!abduction && target > contact_angle)
        target = contact_angle + 0.45 * (target - contact_angle);
      robot_angle[j] += (target - robot_angle[j]) * 0.02;
      const double load = std::max(0.0, human_angle - robot_angle[j]);
      state.position_rad[j] = robot_angle[j];
      state.effort_nm[j] = 0.35 * load + 0.002 * encoder_noise(rng);
      human.angle_rad[j] = human_angle + encoder_noise(rng);
      robot.angle_rad[j] = robot_angle[j] + encoder_noise(rng);
    }
    const TimeNs host_ns = monotonic_now_ns();
    human.t = {device_ns, host_ns};
    robot.t = {device_ns, host_ns};
    human.seq = robot.seq = seq++;
    command.t = {kNoDeviceTime, host_ns};
    state.t = {device_ns, host_ns};
    sink_.on_encoders(EncoderSide::Human, human);
    sink_.on_encoders(EncoderSide::Robot, robot);
    sink_.on_command(command);
    sink_.on_joint_state(state);

    if (tick % pose_every == 0) {
      PoseSample pose;
      pose.t = {device_ns, monotonic_now_ns()};
      pose.position_m = {0.35 + 0.05 * std::sin(0.5 * t_s) + pose_noise(rng),
                         0.02 * std::cos(0.5 * t_s) + pose_noise(rng),
                         0.20 + 0.03 * closure + pose_noise(rng)};
      const double yaw = 0.2 * std::sin(0.3 * t_s);
      pose.orientation_wxyz = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
      sink_.on_pose(pose);
    }
  }
}

void SyntheticSource::run_camera() {
  const int w = config_.camera_width;
  const int h = config_.camera_height;
  const TimeNs period_ns = static_cast<TimeNs>(1e9 / config_.camera_fps);
  const TimeNs t0 = monotonic_now_ns();
  std::uint64_t state = config_.seed * 0x9E3779B97F4A7C15ull + 1;
  for (std::uint64_t index = 0; running_.load(); ++index) {
    const TimeNs device_ns = static_cast<TimeNs>(index) * period_ns;
    sleep_until_ns(t0 + device_ns);
    auto pixels = std::make_shared<std::vector<std::uint8_t>>(std::size_t(w) * h * 3);
    draw_noisy_frame(pixels->data(), w, h, double(device_ns) * 1e-9, 8, state);
    FrameSample frame;
    frame.t = {device_ns, monotonic_now_ns()};
    frame.frame_index = index;
    frame.width = w;
    frame.height = h;
    frame.bgr = std::move(pixels);
    sink_.on_frame(frame);
  }
}

}  // namespace seedumi
