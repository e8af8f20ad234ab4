#include "drivers/registry/all_drivers.hpp"

#include "drivers/rig/builtin_drivers.hpp"
#include "drivers/serial/serial_rig.hpp"
#include "drivers/sim/sim_rig_factory.hpp"
#ifdef SEEDUMI_HAVE_SIM_CAMERA
#include "drivers/registry/sim_camera_driver.hpp"
#include "drivers/sim_camera/fisheye_layout.hpp"
#endif
#include "core/errors.hpp"

namespace seedumi {

void register_all_drivers(RigFactory& factory) {
  register_builtin_drivers(factory);
#ifdef SEEDUMI_HAVE_SIM_CAMERA
  register_sim_drivers(factory, build_sim_camera);
#else
  register_sim_drivers(factory);
#endif
  register_serial_drivers(factory);
}

RigConfig rig_config_for(const std::string& rig_argument) {
  if (rig_argument.empty() || rig_argument == "sim") return default_rig_config();
  return load_rig_config(rig_argument);
}

CameraIntrinsics camera_intrinsics_of(const RigConfig& rig) {
  const RoleSpec* camera = rig.role(RigRole::Camera);
  if (camera == nullptr)
    throw ConfigError("rig '" + rig.name + "' (" + rig.source.string() + ") has no camera");
  if (camera->params.has("intrinsics")) return intrinsics_from(camera->params, "intrinsics");
#ifdef SEEDUMI_HAVE_SIM_CAMERA
  if (camera->driver == "sim") return sim_fisheye_intrinsics();
#endif
  throw ConfigError("rig '" + rig.name + "' (" + rig.source.string() + "): its " + camera->driver +
                    " camera has no \"intrinsics\" object (width, height, fx, fy, cx, cy, k, "
                    "fov_deg): add the lens calibration to the rig file");
}

}  // namespace seedumi
