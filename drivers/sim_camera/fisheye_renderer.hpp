#pragma once
// Renders the simulated 150 degree fisheye: MuJoCo draws a few perspective
// views around the mount's optical axis into one offscreen atlas, the atlas is
// read back once, and a remap table built at construction from the KB4
// intrinsics turns it into the fisheye frame (BGR24). Where no OpenGL context
// can be had, frames are a clearly labelled schematic instead (degraded mode).
//
// The mount is a site of the model. With MountAxes::MujocoCamera (the
// default, as in resources/sim/scene.xml, where a <camera> shares the site's
// pose) the site is oriented like a MuJoCo <camera>: it looks along its -z,
// +x is image right and +y image up. With MountAxes::OpenCv its frame is the
// OpenCV camera frame: +z optical axis, +x right, +y down.
//
// Thread: the GL context is current on the thread that constructed the
// renderer; render() must be called on that thread.
#include <cstdint>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "drivers/interfaces/device.hpp"
#include "drivers/sim_camera/fisheye_layout.hpp"
#include "drivers/sim_camera/gl_context.hpp"
#include "drivers/sim_camera/mujoco_support.hpp"
#include "drivers/sim_camera/pose_snapshot.hpp"

namespace seedumi {

enum class MountAxes : std::uint8_t { OpenCv = 0, MujocoCamera };
enum class ShadowMode : std::uint8_t { Off = 0, On };

struct FisheyeRendererConfig {
  CameraIntrinsics intrinsics = sim_fisheye_intrinsics();
  std::string mount_site = "fisheye_mount";
  MountAxes mount_axes = MountAxes::MujocoCamera;
  // Overridden by SEEDUMI_SIM_CAMERA_GL when that is set.
  GlBackend gl_backend = GlBackend::Auto;
  FisheyeLayoutConfig layout;
  // Both off by default: under llvmpipe, shadows cost ~8 ms per view and 4x
  // multisampling triples the frame (docs/CAMERA.md, measured).
  int msaa_samples = 0;
  ShadowMode shadows = ShadowMode::Off;
  int shadow_map_px = 0;  // 0: the model's <quality shadowsize>
};

enum class RenderMode : std::uint8_t { OpenGl = 0, Degraded };

// Milliseconds spent per stage of one frame.
struct FrameCost {
  double pose_ms = 0;    // kinematics of the snapshot, scene update
  double render_ms = 0;  // mjr_render of every view, up to glFinish
  double read_ms = 0;    // mjr_readPixels of the atlas
  double remap_ms = 0;   // cv::remap to the fisheye and RGB -> BGR (or the schematic)
  double total_ms() const { return pose_ms + render_ms + read_ms + remap_ms; }
};

class FisheyeRenderer {
 public:
  // Copies the model (the renderer never touches the caller's). Throws
  // ConfigError when the site does not exist or the intrinsics or layout are
  // invalid; never throws for a missing OpenGL (see mode()).
  FisheyeRenderer(const mjModel& model, FisheyeRendererConfig config);
  ~FisheyeRenderer();
  FisheyeRenderer(const FisheyeRenderer&) = delete;
  FisheyeRenderer& operator=(const FisheyeRenderer&) = delete;

  // Checks what the constructor would reject, without making a GL context.
  static void validate(const mjModel& model, const FisheyeRendererConfig& config);

  // Renders the pose into `bgr`, which is (re)allocated to the intrinsics'
  // size as CV_8UC3 unless it already is (so it may wrap a caller's buffer).
  // Throws ConfigError when the snapshot's sizes do not match the model.
  FrameCost render(const PoseSnapshot& pose, cv::Mat& bgr);
  // Same, from a caller's mjData (only qpos, mocap poses and time are read).
  FrameCost render(const mjData& data, cv::Mat& bgr);

  RenderMode mode() const { return mode_; }
  // The GL context in use, or why there is none.
  const std::string& backend_description() const { return backend_description_; }
  const CameraIntrinsics& intrinsics() const { return config_.intrinsics; }
  const FisheyeLayout& layout() const { return layout_; }
  // The atlas of the last frame, rows bottom-up, RGB (empty in degraded mode).
  const cv::Mat& last_atlas() const { return atlas_; }

 private:
  struct Gl;
  void pose(const PoseSnapshot& pose);
  void camera_axes(cv::Vec3d& position, cv::Matx33d& world_from_camera) const;
  void render_gl(cv::Mat& bgr, FrameCost& cost);
  void render_degraded(cv::Mat& bgr);

  FisheyeRendererConfig config_;
  MujocoModelPtr model_;
  MujocoDataPtr data_;
  int site_id_ = -1;
  FisheyeLayout layout_;
  RenderMode mode_ = RenderMode::Degraded;
  std::string backend_description_;
  std::unique_ptr<Gl> gl_;
  cv::Mat atlas_;
  PoseSnapshot scratch_;
};

}  // namespace seedumi
