#include "drivers/registry/live_rig.hpp"

#include "drivers/registry/all_drivers.hpp"
#include "drivers/synthetic/synthetic_source.hpp"

namespace seedumi {

LiveRig::LiveRig(const std::string& rig_argument, SampleSink& sink, CameraUse camera) {
  if (rig_argument == "synthetic") {
    SyntheticSourceConfig config;
    config.camera_enabled = camera == CameraUse::On;
    synthetic_ = std::make_unique<SyntheticSource>(config, sink);
    name_ = "synthetic";
    has_camera_ = config.camera_enabled;
    return;
  }
  build(rig_config_for(rig_argument), sink, camera);
}

LiveRig::LiveRig(RigConfig config, SampleSink& sink, CameraUse camera) {
  build(std::move(config), sink, camera);
}

void LiveRig::build(RigConfig config, SampleSink& sink, CameraUse camera) {
  if (camera == CameraUse::Off) config.roles.erase(RigRole::Camera);
  RigFactory factory;
  register_all_drivers(factory);
  rig_ = std::make_unique<Rig>(factory.build(config, sink));
  name_ = config.name;
  has_camera_ = rig_->camera() != nullptr;
}

LiveRig::~LiveRig() {
  stop();
}

void LiveRig::start() {
  if (rig_) rig_->start();
  if (synthetic_) synthetic_->start();
}

void LiveRig::stop() {
  if (rig_) rig_->stop();
  if (synthetic_) synthetic_->stop();
}

}  // namespace seedumi
