#pragma once
// What the session panel drives: the recording controller and the catalog in
// the studio, a fake in tests. The panel owns the operator's workflow
// (countdown, labels, counters); the backend only does what it is told.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include <QString>
#include <QStringList>

namespace seedumi {

struct SessionChoice {
  QString name;   // identifier stored in the catalog, e.g. airpods_insertion
  QString title;  // what the operator reads; the name is shown when empty
  // Sim tasks only: the catalog task and object the task records as (its episodes carry these
  // whatever the Task and Object pickers say, so the panel shows them there).
  QString catalog_task{};
  QString catalog_object{};
};

struct SessionEpisodeRequest {
  QString task;
  QString object;
  QString operator_name;
};

// How the demonstrations of this session are made (paper: H human demo, T teleoperation).
enum class CollectionMethod : std::uint8_t { HumanDemo = 0, Teleoperation };

enum class MappingChoiceKind : std::uint8_t {
  Learned = 0,    // a catalog mapping (P- or P+) that passed validation
  SimIdealDebug,  // the simulator's ideal inverse: debugging only, never condition T
};

struct SessionMappingChoice {
  QString uid;
  QString title;  // what the operator reads, e.g. "P+ p_plus-20261219-..."
  MappingChoiceKind kind = MappingChoiceKind::Learned;
};

// What the rig should run: a sim task (empty: none, the calibration schedule), the method and,
// for teleoperation, the mapping.
struct SessionSetup {
  QString sim_task;
  CollectionMethod method = CollectionMethod::HumanDemo;
  QString mapping_uid;
  MappingChoiceKind mapping_kind = MappingChoiceKind::Learned;
};

// The randomised start of the task demo about to be (or being) recorded.
struct SessionTaskStart {
  QString task;
  std::uint64_t demo = 0;  // the rig's demo counter
  std::uint64_t seed = 0;
  QStringList start_poses;  // one line per body: "spray_can  x 0.452 y 0.013 m  yaw +7.1°"
};

enum class VerdictOutcome : std::uint8_t { Failure = 0, Success };

// The task's success detector at the end of an episode.
struct SessionVerdict {
  QString detector;
  VerdictOutcome outcome = VerdictOutcome::Failure;
  QString reason;
};

// The teleoperation loop, as the operator needs it.
enum class TeleopLinkState : std::uint8_t {
  Off = 0,     // not teleoperating
  Running,     // the robot follows the operator
  StreamLost,  // the human stream was lost: the robot holds until Resume
  Stopped,     // e-stop or a guard fault: the hand is off until the setup is applied again
};

struct SessionEpisodeResult {
  QString uid;
  QString status;  // "complete", "recovered", ...
  double duration_s = 0.0;
  QString folder;  // where the episode's files went
  QString error;   // non-empty when the recorder failed during the episode
  CollectionMethod method = CollectionMethod::HumanDemo;
  std::optional<SessionVerdict> verdict;  // sim tasks: the detector's, already in the catalog
};

class SessionBackend {
 public:
  virtual ~SessionBackend() = default;
  virtual std::vector<SessionChoice> tasks() const = 0;
  virtual std::vector<SessionChoice> objects() const = 0;
  // Each of these throws std::exception (with a message for the operator) when it cannot.
  virtual QString start_episode(const SessionEpisodeRequest& request) = 0;  // returns the uid
  virtual SessionEpisodeResult stop_episode() = 0;
  virtual void set_success(const QString& uid, std::optional<bool> success) = 0;
  virtual void discard(const QString& uid) = 0;

  // Sim tasks and teleoperation. A backend without them (a hardware rig without a sim, a test)
  // keeps these defaults: no tasks, no mappings, and apply_setup refuses anything but the
  // plain human demo.
  virtual std::vector<SessionChoice> sim_tasks() const { return {}; }
  virtual std::vector<SessionMappingChoice> teleop_mappings() const { return {}; }
  // What the rig runs now: the studio may start on a task rig file or with --task/--method, so
  // the panel reads this instead of assuming the plain human demo.
  virtual SessionSetup current_setup() const { return {}; }
  // Rebuilds the rig for the setup; only called while no episode is recorded.
  virtual void apply_setup(const SessionSetup& setup) {
    if (!setup.sim_task.isEmpty() || setup.method != CollectionMethod::HumanDemo)
      throw std::runtime_error("this rig offers no sim tasks and no teleoperation");
  }
  virtual std::optional<SessionTaskStart> task_start() const { return std::nullopt; }
  // True once the task's script has ended during the episode: the panel stops it then.
  virtual bool task_demo_finished() const { return false; }
  virtual TeleopLinkState teleop_state() const { return TeleopLinkState::Off; }
  virtual QString teleop_state_text() const { return {}; }
  // Any time; must act at once (the hand is disabled before it returns).
  virtual void estop() {}
  virtual void request_resume() {}
};

}  // namespace seedumi
