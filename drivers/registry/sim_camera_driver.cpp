#include "drivers/registry/sim_camera_driver.hpp"

#include "drivers/registry/sim_rig_poses.hpp"

#include "core/errors.hpp"
#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim/sim_rig.hpp"
#include "drivers/sim/sim_rig_factory.hpp"
#include "drivers/sim_camera/mujoco_support.hpp"
#include "drivers/sim_camera/sim_fisheye_camera.hpp"

namespace seedumi {
namespace {

// The camera renders the scene the rig simulates: the calibration scene is generated at load
// time from the object files (load_mujoco_model), so reading its XML directly would show a
// table without objects.
MujocoModelPtr camera_model(const std::filesystem::path& scene) {
  const ModelPtr model = load_mujoco_model(scene);
  return clone_mujoco_model(*model);
}

// Owns what the camera borrows (the model and the pose bridge), in order.
class SimCameraBundle final : public Camera {
 public:
  SimCameraBundle(std::shared_ptr<SimRig> rig, SampleSink& sink)
      : rig_(std::move(rig)),
        model_(camera_model(rig_->scene_path())),
        poses_(*rig_, *model_),
        camera_(*model_, poses_, sink) {}
  std::string name() const override { return camera_.name(); }
  void start() override { camera_.start(); }
  void stop() override { camera_.stop(); }
  DeviceStatus status() const override { return camera_.status(); }
  CameraIntrinsics intrinsics() const override { return camera_.intrinsics(); }

 private:
  std::shared_ptr<SimRig> rig_;
  MujocoModelPtr model_;
  SimRigPoses poses_;
  SimFisheyeCamera camera_;
};

}  // namespace

std::shared_ptr<Device> build_sim_camera(const DriverBuildContext& ctx) {
  return std::make_shared<SimCameraBundle>(shared_sim_rig(ctx), ctx.sink);
}

}  // namespace seedumi
