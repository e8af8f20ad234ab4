// The camera on the rig's own scene (resources/sim/scene.xml, written by the
// rig): the mount site is found, the frame shows the scene inside the KB4
// circle, the objects in clear sight are where KB4 puts them, and moving the
// wrist moves the view.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "drivers/sim/mujoco_model.hpp"
#include "drivers/sim_camera/fisheye_renderer.hpp"
#include "sim_camera_test_support.hpp"

namespace seedumi {
namespace {

constexpr const char* kObjects[] = {"rigid_block", "marker_pen", "rubber_ball", "foam_cylinder",
                                    "sponge_block"};

// Angle between two colours as RGB directions (lighting changes brightness, not hue).
double hue_angle_deg(const cv::Vec3b& bgr, const float* rgba) {
  const cv::Vec3d a(bgr[2], bgr[1], bgr[0]);
  const cv::Vec3d b(rgba[0], rgba[1], rgba[2]);
  const double n = cv::norm(a) * cv::norm(b);
  if (n <= 0) return 180.0;
  return std::acos(std::clamp(a.dot(b) / n, -1.0, 1.0)) * 180.0 / CV_PI;
}

class RigSceneCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(test::rig_scene_path()))
      GTEST_SKIP() << "no rig scene at " << test::rig_scene_path();
    // The scene as the rig loads it: its objects come from the object files at load time.
    model_ = clone_mujoco_model(*load_mujoco_model(test::rig_scene_path()));
    data_ = MujocoDataPtr(mj_makeData(model_.get()));
    mj_forward(model_.get(), data_.get());
  }
  MujocoModelPtr model_;
  MujocoDataPtr data_;
};

TEST_F(RigSceneCameraTest, ShowsTheObjectsWhereKb4PutsThem) {
  FisheyeRenderer renderer(*model_, {});
  cv::Mat frame;
  renderer.render(*data_, frame);
  if (renderer.mode() == RenderMode::Degraded) {
    EXPECT_GT(test::banner_red_fraction(frame, 336), 0.95);
    return;
  }
  const auto& in = renderer.intrinsics();
  EXPECT_GT(test::colour_count(frame), 200);
  EXPECT_EQ(test::lit_pixels_outside(frame, in, image_circle_radius_px(in) + 1.5), 0);

  const int site = mj_name2id(model_.get(), mjOBJ_SITE, "fisheye_mount");
  const mjtNum* eye = data_->site_xpos + 3 * site;
  int checked = 0;
  for (const char* name : kObjects) {
    const int geom = mj_name2id(model_.get(), mjOBJ_GEOM, name);
    if (geom < 0) continue;
    const cv::Vec3d centre = test::geom_position(*model_, *data_, name);
    // Only objects whose centre the mount sees directly (nothing in between).
    mjtNum dir[3] = {centre[0] - eye[0], centre[1] - eye[1], centre[2] - eye[2]};
    const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
    int hit = -1;
    mj_ray(model_.get(), data_.get(), eye, dir, groups, 1, -1, &hit);
    if (hit != geom) continue;
    const cv::Point2d px = test::expected_pixel(*model_, *data_, "fisheye_mount", centre, in);
    if (std::hypot(px.x - in.cx, px.y - in.cy) > image_circle_radius_px(in) - 10) continue;
    ++checked;
    const float* rgba = model_->geom_rgba + 4 * geom;
    int matching = 0;
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx) {
        const cv::Vec3b p =
            frame.at<cv::Vec3b>(int(std::lround(px.y)) + dy, int(std::lround(px.x)) + dx);
        if (hue_angle_deg(p, rgba) < 12.0) ++matching;
      }
    EXPECT_GT(matching, 81 / 2) << name << " expected around " << px;
  }
  EXPECT_GE(checked, 1) << "no object of the rig scene is in clear sight of the mount";
}

TEST_F(RigSceneCameraTest, MovingTheWristMovesTheView) {
  FisheyeRenderer renderer(*model_, {});
  cv::Mat before, after;
  renderer.render(*data_, before);
  before = before.clone();
  ASSERT_GT(model_->nmocap, 0);
  data_->mocap_pos[2] += 0.05;  // lift the hand 5 cm
  renderer.render(*data_, after);
  cv::Mat diff;
  cv::absdiff(before, after, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 10000);
}

}  // namespace
}  // namespace seedumi
