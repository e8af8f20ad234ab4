#pragma once
// RealMan RX75 arm over its JSON-over-TCP API (port 8080 in the vendor's
// examples). One thread owns the socket: it connects with a timeout, streams
// the latest wrist target (movep_canfd, at most once per command period;
// targets in between replace each other, they never queue), polls the arm
// state, and on a refused or lost connection retries with a doubling
// back-off. Nothing here blocks the caller: set_pose_target() only stores.
//
// State comes from polling get_current_arm_state over the same connection;
// the controller's UDP push (set_realtime_push) is not used, because it needs
// this host's address configured on the arm.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "drivers/interfaces/device.hpp"
#include "drivers/realman/realman_protocol.hpp"

namespace seedumi {

// The arm's measured pose can stand in for the wrist-pose stream on a rig
// without a tracker; by default it is only kept for latest_pose().
enum class ArmPosePublishing : std::uint8_t { Off = 0, AsWristPose };

struct RealManArmConfig {
  std::string host = "192.168.1.18";
  int port = 8080;
  int connect_timeout_ms = 1000;
  // Vendor: pass-through over Ethernet runs at 10-20 ms periods at best.
  int command_period_ms = 20;
  int state_period_ms = 20;
  // No reply at all for this long: the connection is taken as dead.
  int reply_timeout_ms = 1000;
  int reconnect_min_ms = 200;
  int reconnect_max_ms = 5000;
  realman::MotionSettings motion;
  ArmPosePublishing publish_pose = ArmPosePublishing::Off;
};

class RealManArm final : public RobotArm {
 public:
  // ConfigError for an out-of-range setting (port, periods).
  RealManArm(RealManArmConfig config, SampleSink& sink);
  ~RealManArm() override;
  RealManArm(const RealManArm&) = delete;
  RealManArm& operator=(const RealManArm&) = delete;

  std::string name() const override;
  void start() override;
  void stop() override;
  DeviceStatus status() const override;

  // Non-finite targets are refused here (counted, shown in status), never sent.
  void set_pose_target(const PoseSample& target) override;
  std::optional<PoseSample> latest_pose() const override;

  const RealManArmConfig& config() const { return config_; }
  bool connected() const { return connected_.load(); }
  std::uint64_t connections() const { return connections_.load(); }
  std::uint64_t commands_sent() const { return commands_sent_.load(); }
  std::uint64_t states_received() const { return states_received_.load(); }
  std::uint64_t commands_refused() const { return commands_refused_.load(); }
  std::uint64_t targets_rejected() const { return targets_rejected_.load(); }
  std::uint64_t disconnects() const { return disconnects_.load(); }
  std::string last_disconnect() const;  // why the last connection ended, in words

 private:
  enum class Phase : std::uint8_t { Idle = 0, Connecting, Connected, Retrying };
  void run();
  int connect_once(std::string& error);  // a connected socket, or -1 with error set
  std::string session(int fd);           // returns why the connection ended
  bool send_all(int fd, const std::string& bytes, std::string& error);
  void handle_message(const std::string& text);
  bool wait_wakeup(int timeout_ms);  // false when stopping
  void wake();
  void set_phase(Phase phase, std::string detail);

  RealManArmConfig config_;
  SampleSink& sink_;
  int wake_pipe_[2] = {-1, -1};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> connected_{false};
  std::thread thread_;
  std::mutex start_mutex_;

  mutable std::mutex target_mutex_;
  std::optional<PoseSample> pending_target_;

  mutable std::mutex state_mutex_;
  std::optional<PoseSample> latest_pose_;
  Phase phase_ = Phase::Idle;
  std::string phase_detail_;  // e.g. the last connect error
  std::uint32_t arm_error_ = 0;
  std::string last_refused_;
  std::string last_disconnect_;

  realman::JsonObjectSplitter splitter_;
  std::atomic<std::uint64_t> connections_{0};
  std::atomic<std::uint64_t> commands_sent_{0};
  std::atomic<std::uint64_t> states_received_{0};
  std::atomic<std::uint64_t> commands_refused_{0};
  std::atomic<std::uint64_t> targets_rejected_{0};
  std::atomic<std::uint64_t> unreadable_replies_{0};
  std::atomic<std::uint64_t> disconnects_{0};
};

}  // namespace seedumi
