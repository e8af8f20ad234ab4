#include "drivers/sim/sim_rig_factory.hpp"

#include "drivers/sim/sim_rig.hpp"
#include "drivers/sim/sim_rig_config.hpp"

namespace seedumi {
namespace {

constexpr const char* kSharedKey = "sim:rig";

ParamSpec spec(std::string name, ParamType type, std::string help,
               std::vector<std::string> choices = {}) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = type;
  p.help = std::move(help);
  p.choices = std::move(choices);
  return p;
}

ParamSpec bounded(ParamSpec p, double min, double max) {
  p.min = min;
  p.max = max;
  return p;
}

}  // namespace

// Every role shares one SimRig: the first role built decides its settings,
// so they are read from whichever role names them (normally none do).
std::shared_ptr<SimRig> shared_sim_rig(const DriverBuildContext& ctx) {
  return ctx.shared.get_or_make<SimRig>(kSharedKey, [&] {
    SimRigConfig config;
    if (ctx.params.has("config"))
      config = load_sim_rig_config(ctx.resolve(ctx.params.string("config")));
    if (ctx.params.has("seed"))
      config.seed = static_cast<std::uint64_t>(ctx.params.integer("seed"));
    if (ctx.params.has("robot_drive")) {
      config.drive = ctx.params.string("robot_drive") == "external" ? RobotDrive::External
                                                                    : RobotDrive::MirrorHuman;
    }
    if (ctx.params.has("hand_transport_delay_ms"))
      config.latency.hand_transport_delay_ms = ctx.params.number("hand_transport_delay_ms");
    if (ctx.params.has("servo_delay_ms"))
      config.latency.servo_delay_ms = ctx.params.number("servo_delay_ms");
    return new SimRig(std::move(config), ctx.sink);
  });
}

namespace {

std::shared_ptr<Device> build_sim(const DriverBuildContext& ctx, const DriverBuilder& camera) {
  if (ctx.role == RigRole::Camera) {
    if (!camera) ctx.params.fail("driver", "this program was built without the simulated camera");
    return camera(ctx);
  }
  auto rig = shared_sim_rig(ctx);
  // Aliasing pointers: each role's device lives inside the shared rig.
  switch (ctx.role) {
    case RigRole::HumanEncoders:
      return std::shared_ptr<Device>(rig, &rig->human_encoders());
    case RigRole::RobotEncoders:
      return std::shared_ptr<Device>(rig, &rig->robot_encoders());
    case RigRole::RobotHand:
      return std::shared_ptr<Device>(rig, &rig->hand());
    case RigRole::RobotArm:
      return std::shared_ptr<Device>(rig, &rig->arm());
    case RigRole::WristPose:
      return std::shared_ptr<Device>(rig, &rig->wrist_pose());
    case RigRole::Camera:
      break;
  }
  return nullptr;
}

}  // namespace

void register_sim_drivers(RigFactory& factory, DriverBuilder camera) {
  DriverDescriptor d;
  d.name = "sim";
  d.description = "the simulated shared-exoskeleton rig on MuJoCo (docs/RIG.md)";
  d.roles = {RigRole::HumanEncoders, RigRole::RobotEncoders, RigRole::RobotHand,
             RigRole::RobotArm,      RigRole::WristPose,     RigRole::Camera};
  d.params = {
      spec("config", ParamType::String,
           "sim rig settings file (scene, seeds, schedule), docs/RIG.md"),
      spec("seed", ParamType::Integer, "seed of the virtual operator"),
      spec("robot_drive", ParamType::String,
           "mirror_human: the robot follows the operator; external: commands come from the studio",
           {"mirror_human", "external"}),
      bounded(
          spec("hand_transport_delay_ms", ParamType::Number,
               "host -> hand link delay of external commands in ms (default 2), docs/TELEOP.md"),
          0.0, 1000.0),
      bounded(spec("servo_delay_ms", ParamType::Number,
                   "hand controller delay before a new set-point acts, ms (default 3)"),
              0.0, 1000.0),
  };
  d.build = [camera](const DriverBuildContext& ctx) { return build_sim(ctx, camera); };
  factory.add(std::move(d));
}

}  // namespace seedumi
