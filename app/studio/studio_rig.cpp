#include "app/studio/studio_rig.hpp"

#include "core/errors.hpp"
#include "drivers/registry/all_drivers.hpp"
#include "drivers/rig/rig_factory.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi::studio {
namespace {

bool is_sim_config(const RigConfig& config) {
  const auto human = config.roles.find(RigRole::HumanEncoders);
  return human != config.roles.end() && human->second.driver == "sim";
}

}  // namespace

StudioRig::StudioRig(const std::string& rig_argument) : base_argument_(rig_argument) {
  // "synthetic" is no rig file: LiveRig builds the stand-in itself.
  sim_base_ = rig_argument != "synthetic" && is_sim_config(rig_config_for(rig_argument));
  rig_ = std::make_unique<LiveRig>(rig_argument, tap_, CameraUse::On);
  base_task_ = running_task();
}

// The rig must stop pushing before the hub it pushes into goes away.
StudioRig::~StudioRig() {
  stop();
}

void StudioRig::start() {
  rig_->start();
  started_ = true;
}

void StudioRig::stop() {
  stop_teleop();
  rig_->stop();
  release_teleop();
  started_ = false;
}

void StudioRig::rebuild(const std::string& sim_task, StudioRobotDrive drive) {
  if (!sim_base_) throw ConfigError("sim tasks and teleoperation need the sim rig (--rig sim)");
  // The task's rig file sits beside its task file: resources/rigs/sim-task-<name>.json.
  const std::filesystem::path task_rig =
      default_task_file(sim_task).parent_path().parent_path().parent_path() / "rigs" /
      ("sim-task-" + sim_task + ".json");
  if (!sim_task.empty() && !std::filesystem::is_regular_file(task_rig))
    throw ConfigError("no sim task '" + sim_task + "': there is no " + task_rig.string());
  // The rig file the studio was started on when it runs what is asked (it may carry the
  // operator's own latencies); "none" on a task rig file is the plain sim rig.
  const std::string argument = sim_task == base_task_ ? base_argument_
                               : sim_task.empty()     ? std::string("sim")
                                                      : task_rig.string();
  RigConfig config = rig_config_for(argument);
  for (auto& [role, spec] : config.roles) {
    if (spec.driver != "sim") continue;
    nlohmann::json p = spec.params.json();
    p["robot_drive"] = drive == StudioRobotDrive::Teleoperation ? "external" : "mirror_human";
    const std::string context = spec.params.context();
    spec.params = DriverParams(p, context);
  }
  const bool was_started = started_;
  // Built before the old one goes, so a bad file leaves the studio on the rig it had; the new
  // one pushes nothing until started.
  auto next = std::make_unique<LiveRig>(std::move(config), tap_, CameraUse::On);
  stop_teleop();
  rig_->stop();
  release_teleop();  // nothing calls into the loop once the rig has stopped
  rig_ = std::move(next);
  if (was_started) start();
}

SimRig* StudioRig::sim_rig() {
  Rig* rig = rig_->rig();
  if (rig == nullptr) return nullptr;
  auto* device = dynamic_cast<SimRigDevice*>(rig->encoders(EncoderSide::Human).get());
  return device != nullptr ? &device->sim_rig() : nullptr;
}

std::string StudioRig::running_task() {
  SimRig* sim = sim_rig();
  if (sim == nullptr || !sim->config().task_file) return {};
  return load_task_spec(*sim->config().task_file).name;
}

void StudioRig::start_teleop(std::unique_ptr<TeleopMapper> mapper) {
  if (loop_) throw ConfigError("teleoperation already set up; rebuild the rig first");
  Rig* rig = rig_->rig();
  if (rig == nullptr || !rig->hand() || !rig->encoders(EncoderSide::Human))
    throw ConfigError("rig '" + name() + "' has no robot hand or no human exoskeleton");
  mapper_ = std::move(mapper);
  loop_ = std::make_unique<TeleopLoop>(*mapper_, *rig->hand(), rig->arm().get());
  tap_.attach(loop_.get());
  runner_ = std::make_unique<TeleopRunner>(*loop_);
  try {
    runner_->start();
  } catch (...) {
    stop_teleop();  // the loop itself stays until the rig stops (release_teleop)
    throw;
  }
}

void StudioRig::stop_teleop() {
  if (runner_) runner_->stop();
  tap_.attach(nullptr);
}

void StudioRig::release_teleop() {
  runner_.reset();
  loop_.reset();
  mapper_.reset();
}

std::optional<FisheyeLens> StudioRig::fisheye_lens() {
  Rig* rig = rig_->rig();
  if (rig == nullptr || rig->camera() == nullptr) return std::nullopt;
  const CameraIntrinsics in = rig->camera()->intrinsics();
  return FisheyeLens{in.width, in.height, in.fx, in.fy, in.cx, in.cy, in.k, in.fov_deg};
}

void StudioRig::estop_rollout() {
  rollout_estop_.store(true);
  if (!rollout_holds_hand_.load() || rig_ == nullptr) return;
  Rig* devices = rig_->rig();
  if (devices != nullptr && devices->hand()) devices->hand()->disable();
}

}  // namespace seedumi::studio
