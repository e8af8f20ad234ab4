#pragma once
// The simulated rig as live drivers: one physics thread steps the RigEngine
// at 1 kHz in real time and pushes every sample into the SampleSink (human
// and robot encoders, robot commands and joint state at 1 kHz, the wrist
// pose at 200 Hz, an event at each new activity). The devices it exposes
// implement the driver interfaces, so the studio and `seedumi record` can use
// it in place of drivers/synthetic. Starting any device starts the thread;
// a device that is stopped stops delivering its stream; the thread ends when
// every device is stopped (or on stop()).
// Camera: the fisheye is rendered elsewhere (drivers/sim_camera/) from its own
// copy of scene_path(), posed from snapshot(); nothing here renders.
#include <atomic>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/stream/sample_sink.hpp"
#include "drivers/interfaces/device.hpp"
#include "drivers/sim/rig_engine.hpp"

namespace seedumi {

struct SimRigStats {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;     // started more than 2 ms after their deadline
  std::uint64_t skipped_ticks = 0;  // dropped after falling more than 1 s behind
  double real_time_factor = 0.0;    // simulated seconds per wall second since start
  int instabilities = 0;
  SimObject object = SimObject::FreeSpace;
  MotionPhase phase = MotionPhase::Rest;
  std::uint32_t robot_joints_at_effort_limit = 0;
  LiveDiscrepancy discrepancy;
};

class SimRig;
// Implemented by every SimRig device, so a program holding only the generic rig (the studio)
// can reach the simulation behind it: dynamic_cast a device to SimRigDevice.
class SimRigDevice {
 public:
  virtual ~SimRigDevice() = default;
  virtual SimRig& sim_rig() const = 0;
};

// Builds a SimRig's device adapters (sim_rig_devices.cpp).
struct SimRigDevices {
  static void create(SimRig& rig);
};

class SimRig {
 public:
  // Loads both simulations (throws ConfigError for a bad scene).
  SimRig(SimRigConfig config, SampleSink& sink);
  ~SimRig();
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  void start();  // every device
  void stop();   // every device; joins the physics thread
  bool running() const { return running_.load(); }

  EncoderSource& human_encoders();
  EncoderSource& robot_encoders();
  RobotHand& hand();
  PoseSource& wrist_pose();
  RobotArm& arm();

  DeviceStatus status() const;
  SimRigStats stats() const;
  SceneSnapshot snapshot(EncoderSide side) const;
  // Task scenes (config().task_file): the demo in progress and the last verdict, as of the
  // newest tick; restart_task() asks the physics thread to begin the next demo at its next tick
  // (task_status().episode grows when it has).
  LiveTaskStatus task_status() const;
  void restart_task();
  const std::filesystem::path& scene_path() const { return config_.scene; }
  const SimRigConfig& config() const { return config_; }

  enum class Stream : std::uint8_t { HumanEncoders = 0, RobotEncoders, Hand, Pose, Arm };
  static constexpr std::size_t kStreams = 5;

  // Called by the device adapters.
  void start_stream(Stream stream);
  void stop_stream(Stream stream);
  bool stream_on(Stream stream) const { return streams_[static_cast<std::size_t>(stream)].load(); }
  void command_hand(const JointVector& position_rad);
  void command_arm(const PoseSample& target);
  void set_hand_servo_mode(HandSim::ServoMode mode);
  bool hand_enabled() const { return hand_enabled_.load(); }
  std::optional<JointStateSample> latest_joint_state() const;
  std::optional<PoseSample> latest_arm_pose() const;
  std::uint64_t ignored_commands() const { return ignored_commands_.load(); }

 private:
  void ensure_thread();  // starts the tick thread unless it runs
  void run();
  void publish(const RigTickOutput& out);

  SimRigConfig config_;
  SampleSink& sink_;
  std::unique_ptr<RigEngine> engine_;
  std::array<std::atomic<bool>, kStreams> streams_{};
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> hand_enabled_{true};
  std::atomic<std::uint64_t> ignored_commands_{0};
  std::thread thread_;
  std::mutex lifecycle_mutex_;

  // Inbox (other threads -> physics thread) and outbox (the other way).
  mutable std::mutex mailbox_mutex_;
  std::optional<JointVector> pending_targets_;
  // set_targets calls in flight on the host -> hand link, due on the monotonic clock.
  struct InFlight {
    TimeNs due_ns = 0;
    JointVector position_rad{};
  };
  std::deque<InFlight> in_flight_;
  std::optional<WristPose> pending_arm_target_;
  std::optional<HandSim::ServoMode> pending_servo_mode_;
  bool pending_task_restart_ = false;
  LiveTaskStatus task_status_;
  std::optional<JointStateSample> latest_state_;
  std::optional<PoseSample> latest_arm_pose_;
  SceneSnapshot human_snapshot_;
  SceneSnapshot robot_snapshot_;
  SimRigStats stats_;
  std::string failure_;

  // The adapters (sim_rig_devices.cpp).
  std::unique_ptr<EncoderSource> human_device_;
  std::unique_ptr<EncoderSource> robot_device_;
  std::unique_ptr<RobotHand> hand_device_;
  std::unique_ptr<PoseSource> pose_device_;
  std::unique_ptr<RobotArm> arm_device_;
  friend struct SimRigDevices;
};

}  // namespace seedumi
