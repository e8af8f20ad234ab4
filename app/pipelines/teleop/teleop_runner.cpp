#include "app/pipelines/teleop/teleop_runner.hpp"

#include "core/errors.hpp"

namespace seedumi {

TeleopTap::TeleopTap(SampleSink* downstream, HumanInput human)
    : downstream_(downstream), human_(human) {}

void TeleopTap::on_encoders(EncoderSide side, const EncoderSample& sample) {
  if (TeleopLoop* loop = loop_.load()) {
    if (side == EncoderSide::Robot)
      loop->on_robot(sample);
    else if (human_ == HumanInput::FromRig)
      loop->on_human(sample);
  }
  if (downstream_) downstream_->on_encoders(side, sample);
}
void TeleopTap::on_command(const JointCommandSample& sample) {
  if (downstream_) downstream_->on_command(sample);
}
void TeleopTap::on_joint_state(const JointStateSample& sample) {
  if (TeleopLoop* loop = loop_.load()) loop->on_robot_state(sample);
  if (downstream_) downstream_->on_joint_state(sample);
}
void TeleopTap::on_pose(const PoseSample& sample) {
  if (TeleopLoop* loop = loop_.load()) loop->on_pose(sample);
  if (downstream_) downstream_->on_pose(sample);
}
void TeleopTap::on_frame(const FrameSample& sample) {
  if (downstream_) downstream_->on_frame(sample);
}
void TeleopTap::on_event(const EventSample& sample) {
  if (downstream_) downstream_->on_event(sample);
}

TeleopRunner::TeleopRunner(TeleopLoop& loop, TeleopRunnerOptions options)
    : loop_(loop), options_(options) {}

TeleopRunner::~TeleopRunner() {
  stop();
}

void TeleopRunner::start() {
  if (running_.load()) return;
  const TimeNs deadline = monotonic_now_ns() + options_.arm_timeout_ns;
  ArmResult r = loop_.start(monotonic_now_ns());
  while (r == ArmResult::NoJointState && monotonic_now_ns() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    r = loop_.start(monotonic_now_ns());
  }
  if (r != ArmResult::Armed)
    throw Error("teleop: the command guard would not arm (" + std::string(arm_result_name(r)) +
                "): " + loop_.guard_status().last_fault_reason);
  stop_requested_.store(false);
  running_.store(true);
  thread_ = std::thread([this] { run(); });
}

void TeleopRunner::run() {
  while (!stop_requested_.load()) {
    loop_.wait_for_human(options_.idle_wake_ns);
    const TeleopState s = loop_.step(monotonic_now_ns());
    if (s == TeleopState::EStopped || s == TeleopState::Finished) break;
  }
  running_.store(false);
}

void TeleopRunner::stop(const std::string& reason) {
  stop_requested_.store(true);
  if (thread_.joinable()) thread_.join();
  running_.store(false);
  loop_.finish(reason);
}

}  // namespace seedumi
