#pragma once
// CommandGuard: the last check between anything that commands the robot hand
// (mapping, paired replay, teleoperation) and the hand itself. The Wuji SDK has
// no stale-command watchdog and no NaN check, so the studio provides both here.
//
// Deterministic by design: time is passed in by the caller, never read from a
// clock, and the guard owns no threads and no locks (GuardedHand adds a lock
// for callers on several threads). See docs/SAFETY.md for the guarantees and
// the state machine.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/hand/hand_layout.hpp"
#include "core/samples/samples.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

// What the hand is told while a fault (not an e-stop) is latched.
enum class FaultResponse : std::uint8_t {
  StopSending = 0,  // hand stays enabled and keeps the last checked command it received
  DisableHand,      // hand is disabled (motors limp), like an e-stop
};

struct CommandGuardConfig {
  JointVector lower_rad = HandLayout::wuji().lower_limits();
  JointVector upper_rad = HandLayout::wuji().upper_limits();
  // Commands are kept this far inside the limits: the vendor limits are the
  // mechanical ones, and the controller overshoots a little.
  double limit_margin_rad = 0.02;
  // Largest change of any joint between two consecutive commands sent to the
  // hand. 0.004 rad per tick is 4 rad/s at the Wuji's 1 kHz control rate.
  double max_step_rad_per_tick = 0.004;
  // Expected period of incoming commands (100 Hz mapping, replay, teleop).
  TimeNs command_period_ns = 10 * kNsPerMs;
  // No fresh command for longer than this many periods: hold.
  int missed_periods_to_hold = 3;
  FaultResponse fault_response = FaultResponse::StopSending;

  // Step bound for a velocity limit at the hand's control rate; throws ConfigError.
  static double step_for_velocity(double max_velocity_rad_s, double control_rate_hz);
  // Throws ConfigError naming the first bad field.
  void validate() const;
  TimeNs hold_after_ns() const { return command_period_ns * missed_periods_to_hold; }
};

enum class GuardState : std::uint8_t {
  Disarmed = 0,  // nothing is sent; waits for arm()
  Tracking,      // moves the output toward a fresh target, bounded per tick
  Holding,       // no fresh target: repeats the last output
  Faulted,       // latched: nothing is sent until clear_fault()
  EStopped,      // latched: the hand is disabled until clear_fault() and arm()
};
std::string_view guard_state_name(GuardState state);

enum class GuardAction : std::uint8_t {
  Send = 0,     // send GuardOutput::command_rad to the hand
  SendNothing,  // send nothing; the hand keeps its last (checked) command
  DisableHand,  // disable the hand now
};

enum class FaultKind : std::uint8_t {
  None = 0,
  NonFiniteCommand,       // a submitted target held NaN or Inf
  NonFiniteMeasurement,   // the hand reported a NaN/Inf position or effort
  HandFaultBits,          // the hand reported fault bits (over-current, comms lost, ...)
  NoJointState,           // armed, but the hand gave no joint state
  ClockWentBackwards,     // tick times must strictly increase
  MeasurementOutOfRange,  // arm() with the hand outside its limits (calibration?)
  External,               // latch_fault() from outside (driver, operator)
  EmergencyStop,
};
std::string_view fault_kind_name(FaultKind kind);

enum class SubmitResult : std::uint8_t {
  Accepted = 0,
  Clamped,               // accepted after clamping at least one joint into the safe range
  RejectedNonFinite,     // NaN/Inf: rejected, and a fault is latched
  RejectedWhileStopped,  // Faulted or EStopped: ignored
  RejectedOutOfOrder,    // stamped earlier than the previous accepted command
};

enum class ArmResult : std::uint8_t {
  Armed = 0,
  AlreadyArmed,
  NeedsClearFault,     // Faulted or EStopped
  RefusedMeasurement,  // measurement non-finite, faulted or out of range: a fault is latched
  NoJointState,        // (GuardedHand) the hand gave no joint state yet; nothing changed
};
std::string_view arm_result_name(ArmResult result);

struct GuardOutput {
  JointVector command_rad{};  // meaningful only when send()
  GuardState state = GuardState::Disarmed;
  GuardAction action = GuardAction::SendNothing;
  bool send() const { return action == GuardAction::Send; }
};

// Counters for the GUI and CLI; they only grow (clear_fault keeps them).
struct GuardCounters {
  std::uint64_t submitted = 0;
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_while_stopped = 0;
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t clamped = 0;       // accepted commands with at least one joint clamped
  std::uint64_t step_limited = 0;  // ticks at which at least one joint was step-limited
  std::uint64_t holds = 0;         // Tracking -> Holding transitions (stalled source)
  std::uint64_t faults = 0;        // faults latched (e-stops are counted apart)
  std::uint64_t estops = 0;
  std::uint64_t sent = 0;  // ticks that sent a command
};

struct GuardStatus {
  GuardState state = GuardState::Disarmed;
  GuardCounters counters;
  FaultKind last_fault = FaultKind::None;
  std::string last_fault_reason;  // in words; kept after clear_fault so the operator can read it
};
// One line for a status bar or `seedumi` output, e.g.
// "Faulted: command for joint index_pip is NaN | rejected 1 non-finite, ...".
std::string format_guard_status(const GuardStatus& status);

class CommandGuard {
 public:
  explicit CommandGuard(CommandGuardConfig config = {});  // validates; throws ConfigError

  // From the commanding source, at its own rate.
  SubmitResult submit(const JointVector& target_rad, TimeNs now_ns);
  // At the hand's control rate, with the latest measured joint state; tick
  // times must strictly increase (else a fault is latched).
  GuardOutput tick(TimeNs now_ns, const JointStateSample& measured);
  // A tick for which the hand gave no joint state: a fault when armed.
  GuardOutput tick_without_state(TimeNs now_ns);

  // Starts motion from the measured position: the next tick's output is the
  // measured position clamped into the safe range, and later outputs move
  // from there. Only from Disarmed.
  ArmResult arm(const JointStateSample& measured);
  // Back to Disarmed (no fault); the target is discarded.
  void disarm();
  // Latches EStopped from any state; the output says disable the hand.
  void estop();
  // Latches a fault from outside (e.g. the driver lost the hand). Ignored
  // while a fault or e-stop is already latched, so the root cause stays shown.
  void latch_fault(FaultKind kind, std::string reason);
  // The only way out of Faulted/EStopped: to Disarmed, with every target and
  // time base forgotten; motion resumes only through arm(). False if nothing was latched.
  bool clear_fault();

  GuardState state() const { return state_; }
  const GuardCounters& counters() const { return counters_; }
  FaultKind last_fault() const { return last_fault_; }
  const std::string& last_fault_reason() const { return last_fault_reason_; }
  GuardStatus status() const;

  const CommandGuardConfig& config() const { return config_; }
  const JointVector& safe_lower_rad() const { return safe_lower_rad_; }
  const JointVector& safe_upper_rad() const { return safe_upper_rad_; }
  // The last output that was (or, right after arm, will be) sent.
  const JointVector& last_output_rad() const { return output_rad_; }

 private:
  bool advance_clock(TimeNs now_ns);
  bool check_measurement(const JointStateSample& measured);
  void latch(FaultKind kind, std::string reason);
  void forget_targets();
  GuardOutput run(TimeNs now_ns);
  void step_toward_target();
  GuardOutput output(GuardAction action) const { return {output_rad_, state_, action}; }

  CommandGuardConfig config_;
  JointVector safe_lower_rad_{};
  JointVector safe_upper_rad_{};

  GuardState state_ = GuardState::Disarmed;
  GuardCounters counters_;
  FaultKind last_fault_ = FaultKind::None;
  std::string last_fault_reason_;

  // Latest accepted command not yet seen by a tick. Its receive time is fixed
  // by the first tick that sees it (min(stamp, tick time)), so a command
  // stamped in the future cannot stay fresh for longer than one stamped now.
  bool has_pending_ = false;
  JointVector pending_rad_{};
  TimeNs pending_stamp_ns_ = 0;
  bool has_submit_stamp_ = false;
  TimeNs last_submit_stamp_ns_ = 0;

  bool has_target_ = false;
  JointVector target_rad_{};
  TimeNs target_received_ns_ = 0;

  bool has_ticked_ = false;
  TimeNs last_tick_ns_ = 0;

  JointVector output_rad_{};
  bool first_output_pending_ = false;
};

}  // namespace seedumi
