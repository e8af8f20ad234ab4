// RecorderSession's sim-task and teleoperation side: the setup the Session panel picks is
// applied to the studio's rig (a task scene, the robot mirroring the operator or driven by the
// TeleopRunner through a learned mapping), each episode starts a fresh randomised task demo and
// ends with the detector's verdict.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <thread>

#include <QCoreApplication>

#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "app/studio/recorder_session.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/errors.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi::studio {
namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

std::vector<TaskSpec> installed_tasks() {
  std::vector<TaskSpec> out;
  const std::filesystem::path dir = default_task_file("spray").parent_path();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() != ".json") continue;
    out.push_back(load_task_spec(entry.path()));
  }
  std::sort(out.begin(), out.end(),
            [](const TaskSpec& a, const TaskSpec& b) { return a.name < b.name; });
  return out;
}

QString tr_failed_validation() {
  return QCoreApplication::translate("seedumi::studio", "  \u2014 FAILED validation (--mapping)");
}

QString start_line(const TaskStartPose& p) {
  return QStringLiteral("%1  x %2 m  y %3 m  yaw %4\u00B0")
      .arg(q(p.body))
      .arg(p.position_m[0], 0, 'f', 3)
      .arg(p.position_m[1], 0, 'f', 3)
      .arg(p.yaw_rad * 180.0 / 3.14159265358979, 0, 'f', 1);
}

}  // namespace

void RecorderSession::attach_rig(StudioRig* rig) {
  rig_ = rig;
  setup_ = SessionSetup{};
  if (rig_ != nullptr) setup_.sim_task = q(rig_->running_task());
}

std::vector<SessionChoice> RecorderSession::sim_tasks() const {
  std::vector<SessionChoice> out;
  if (rig_ == nullptr || !rig_->is_sim()) return out;
  // Titled with the catalog task it records as: that is what the operator knows it by.
  std::map<std::string, std::string> titles;
  for (const TaskRecord& t : catalog_->tasks()) titles[t.name] = t.title;
  for (const TaskSpec& t : installed_tasks()) {
    const auto title = titles.find(t.catalog_task);
    out.push_back({q(t.name), q(title != titles.end() ? title->second : t.catalog_task),
                   q(t.catalog_task), q(t.object)});
  }
  return out;
}

std::vector<SessionMappingChoice> RecorderSession::teleop_mappings() const {
  std::vector<SessionMappingChoice> out;
  for (const MappingRecord& m : catalog_->mappings()) {
    if (m.kind != "p_plus" && m.kind != "p_minus") continue;
    // One that failed validation only when the session was started on it by name (--mapping):
    // the operator then reads that it failed instead of a mapping the robot does not follow.
    const bool named =
        setup_.mapping_kind == MappingChoiceKind::Learned && setup_.mapping_uid == q(m.uid);
    if (m.validation != MappingValidation::Passed && !named) continue;
    QString title = QStringLiteral("%1 %2").arg(
        m.kind == "p_plus" ? QStringLiteral("P+") : QStringLiteral("P-"), q(m.uid));
    if (m.validation != MappingValidation::Passed) title += tr_failed_validation();
    out.push_back({q(m.uid), title, MappingChoiceKind::Learned});
  }
  if (rig_ != nullptr && rig_->is_sim())
    out.push_back({QStringLiteral("sim-ideal-debug"), QString(), MappingChoiceKind::SimIdealDebug});
  return out;
}

void RecorderSession::apply_setup(const SessionSetup& setup) {
  if (controller_->recording()) throw ConfigError("stop the episode before changing the setup");
  if (rig_ == nullptr) {
    SessionBackend::apply_setup(setup);
    setup_ = setup;
    return;
  }
  const bool teleop = setup.method == CollectionMethod::Teleoperation;
  std::unique_ptr<TeleopMapper> mapper;
  if (teleop) {
    // Loaded first: a bad mapping leaves the rig as it was.
    mapper = setup.mapping_kind == MappingChoiceKind::SimIdealDebug
                 ? sim_ideal_debug_mapper(kDefaultRobotExoSeed)
                 : load_learned_teleop_mapper(root(), *catalog_, setup.mapping_uid.toStdString());
  }
  rig_->rebuild(setup.sim_task.toStdString(),
                teleop ? StudioRobotDrive::Teleoperation : StudioRobotDrive::RigDefault);
  // A task scene is its own rig file: the next episodes' headers name the rig they ran on.
  controller_->set_rig(rig_->name());
  setup_ = setup;
  if (teleop) rig_->start_teleop(std::move(mapper));
}

void RecorderSession::prepare_task_episode(EpisodeRequest& r) {
  if (setup_.method == CollectionMethod::Teleoperation && rig_ != nullptr &&
      rig_->teleop_mapper() != nullptr) {
    const TeleopMapper& m = *rig_->teleop_mapper();
    if (m.kind() == TeleopMapping::Learned) r.mapping_uid = m.uid();
    r.notes = "teleoperation through " + m.uid() + " (" +
              std::string(teleop_mapping_name(m.kind())) + ")";
  }
  SimRig* sim = rig_ != nullptr ? rig_->sim_rig() : nullptr;
  if (setup_.sim_task.isEmpty() || sim == nullptr || !sim->config().task_file) return;
  const TaskSpec spec = load_task_spec(*sim->config().task_file);
  r.task = spec.catalog_task;
  if (!spec.object.empty()) r.object = spec.object;
  // A fresh demo from its own randomised start; wait (briefly) for the physics thread to begin it.
  const std::uint64_t before = sim->task_status().episode;
  sim->restart_task();
  for (int i = 0; i < 200 && sim->task_status().episode == before; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  recording_demo_ = sim->task_status().episode;
}

void RecorderSession::note_task_start() {
  const std::optional<SessionTaskStart> start = task_start();
  if (!start) return;
  controller_->mark("task " + start->task.toStdString() + " demo " + std::to_string(start->demo) +
                    " seed " + std::to_string(start->seed) + ": " +
                    start->start_poses.join(QStringLiteral("; ")).toStdString());
}

std::optional<SessionVerdict> RecorderSession::task_verdict_for_episode() {
  SimRig* sim = rig_ != nullptr ? rig_->sim_rig() : nullptr;
  if (setup_.sim_task.isEmpty() || sim == nullptr || recording_demo_ == 0) return std::nullopt;
  // Stopped before the script ended: this demo is judged as far as it got (restart finishes it).
  if (!task_demo_finished()) {
    sim->restart_task();
    for (int i = 0; i < 200 && sim->task_status().verdict_episode < recording_demo_; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const LiveTaskStatus s = sim->task_status();
  if (!s.verdict || s.verdict_episode != recording_demo_) return std::nullopt;
  SessionVerdict v{q(s.verdict->detector),
                   s.verdict->outcome == TaskOutcome::Success ? VerdictOutcome::Success
                                                              : VerdictOutcome::Failure,
                   q(s.verdict->reason)};
  controller_->mark("detector " + s.verdict->detector + ": " +
                    std::string(task_outcome_name(s.verdict->outcome)) + " (" + s.verdict->reason +
                    ")");
  return v;
}

std::optional<SessionTaskStart> RecorderSession::task_start() const {
  SimRig* sim = rig_ != nullptr ? rig_->sim_rig() : nullptr;
  if (sim == nullptr || !sim->config().task_file) return std::nullopt;
  const LiveTaskStatus s = sim->task_status();
  SessionTaskStart out{q(s.task), s.episode, s.seed, {}};
  for (const TaskStartPose& p : s.start) out.start_poses << start_line(p);
  return out;
}

bool RecorderSession::task_demo_finished() const {
  SimRig* sim = rig_ != nullptr ? rig_->sim_rig() : nullptr;
  if (!recording_ || sim == nullptr || recording_demo_ == 0) return false;
  const LiveTaskStatus s = sim->task_status();
  return s.verdict_episode >= recording_demo_;
}

TeleopLinkState RecorderSession::teleop_state() const {
  TeleopLoop* loop = rig_ != nullptr ? rig_->teleop() : nullptr;
  if (loop == nullptr) return TeleopLinkState::Off;
  switch (loop->state()) {
    case TeleopState::Running:
      return TeleopLinkState::Running;
    case TeleopState::HumanStreamLost:
      return TeleopLinkState::StreamLost;
    case TeleopState::GuardStopped:
    case TeleopState::EStopped:
    case TeleopState::Finished:
      return TeleopLinkState::Stopped;
    case TeleopState::Idle:
      break;
  }
  return TeleopLinkState::Off;
}

QString RecorderSession::teleop_state_text() const {
  TeleopLoop* loop = rig_ != nullptr ? rig_->teleop() : nullptr;
  return loop != nullptr ? q(format_teleop_stats(loop->stats())) : QString();
}

void RecorderSession::estop() {
  if (rig_ != nullptr) rig_->estop_rollout();  // an evaluation campaign's hand
  if (TeleopLoop* loop = rig_ != nullptr ? rig_->teleop() : nullptr) loop->estop();
}

void RecorderSession::request_resume() {
  if (TeleopLoop* loop = rig_ != nullptr ? rig_->teleop() : nullptr) loop->request_resume();
}

std::optional<SessionSetup> session_setup_from_options(const StudioOptions& o,
                                                       RecorderSession& session) {
  if (!o.sim_task && !o.method) return std::nullopt;
  SessionSetup setup = session.current_setup();
  if (o.sim_task) setup.sim_task = QString::fromStdString(*o.sim_task);
  setup.method = o.method == StudioMethod::Teleoperation ? CollectionMethod::Teleoperation
                                                         : CollectionMethod::HumanDemo;
  if (setup.method != CollectionMethod::Teleoperation) return setup;
  const std::vector<SessionMappingChoice> mappings = session.teleop_mappings();
  QStringList offered;
  for (const SessionMappingChoice& m : mappings) {
    offered << m.uid;
    if (o.mapping_uid ? m.uid.toStdString() == *o.mapping_uid
                      : m.kind == MappingChoiceKind::Learned) {
      setup.mapping_uid = m.uid;
      setup.mapping_kind = m.kind;
      return setup;
    }
  }
  if (o.mapping_uid) {
    // Named on purpose (e.g. a tiny calibration to try the loop): allowed, and said.
    for (const MappingRecord& m : session.catalog().mappings()) {
      if (m.uid != *o.mapping_uid || (m.kind != "p_plus" && m.kind != "p_minus")) continue;
      std::cerr << "seedumi-studio: warning: mapping " << m.uid
                << " failed validation; teleoperating through it because --mapping names it\n";
      setup.mapping_uid = QString::fromStdString(m.uid);
      setup.mapping_kind = MappingChoiceKind::Learned;
      return setup;
    }
  }
  if (o.mapping_uid)
    throw ConfigError("--mapping: no P+ or P- mapping '" + *o.mapping_uid + "' in " +
                      session.root().path().string() +
                      " (offered: " + offered.join(QStringLiteral(", ")).toStdString() + ")");
  throw ConfigError("--method teleop needs a validated mapping and " +
                    session.root().path().string() +
                    " has none: make one with `seedumi calibrate all --save`, or pass "
                    "--mapping sim-ideal-debug to debug with the sim's ideal mapping");
}

}  // namespace seedumi::studio
