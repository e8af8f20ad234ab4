#pragma once
// Every driver family this build has, registered into one factory, and the
// rig a `--rig` argument names: "sim" (the built-in default rig file) or the
// path of a rig file (resources/rigs/*.json).
#include <string>

#include "drivers/interfaces/device.hpp"
#include "drivers/rig/rig_factory.hpp"

namespace seedumi {

void register_all_drivers(RigFactory& factory);

// ConfigError naming the file, role and field for a bad rig file.
RigConfig rig_config_for(const std::string& rig_argument);

// The lens of the rig's camera without opening it: the sim camera's own, or
// the "intrinsics" object of any other camera driver. ConfigError naming the
// rig when it has no camera or its camera's lens is not written down.
CameraIntrinsics camera_intrinsics_of(const RigConfig& rig);

}  // namespace seedumi
