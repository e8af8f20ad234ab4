#include "app/studio/studio_rig.hpp"

#include "drivers/rig/rig_factory.hpp"

namespace seedumi::studio {

StudioRig::StudioRig(const std::string& rig_argument) : rig_(rig_argument, hub_, CameraUse::On) {}

// The rig must stop pushing before the hub it pushes into goes away.
StudioRig::~StudioRig() {
  stop();
}

void StudioRig::start() {
  rig_.start();
}

void StudioRig::stop() {
  rig_.stop();
}

std::optional<FisheyeLens> StudioRig::fisheye_lens() {
  Rig* rig = rig_.rig();
  if (rig == nullptr || rig->camera() == nullptr) return std::nullopt;
  const CameraIntrinsics in = rig->camera()->intrinsics();
  return FisheyeLens{in.width, in.height, in.fx, in.fy, in.cx, in.cy, in.k, in.fov_deg};
}

}  // namespace seedumi::studio
