// The generated models: the scene, both URDFs and the meshes load in MuJoCo
// with the hand layout's joints and limits; bad models and configs give a
// clear ConfigError (MuJoCo's text included), never a crash.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "drivers/sim/hand_sim.hpp"
#include "drivers/sim/sim_rig_config.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

fs::path resources() {
  return fs::path(SEEDUMI_SOURCE_DIR) / "resources";
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test_sim_model" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string load_error(const fs::path& path) {
  try {
    (void)load_scene(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_hand_joints(const mjModel& m, const std::string& what) {
  const auto& hand = HandLayout::wuji();
  for (const auto& j : hand.joints()) {
    const int id = mj_name2id(&m, mjOBJ_JOINT, std::string(j.name).c_str());
    ASSERT_GE(id, 0) << what << " lacks " << j.name;
    EXPECT_EQ(m.jnt_type[id], mjJNT_HINGE);
    EXPECT_NEAR(m.jnt_range[2 * id], j.limits.lower_rad, 1e-6) << what << " " << j.name;
    EXPECT_NEAR(m.jnt_range[2 * id + 1], j.limits.upper_rad, 1e-6) << what << " " << j.name;
  }
  EXPECT_EQ(m.njnt, static_cast<int>(kJointCount)) << what;
}

}  // namespace

TEST(SimModel, SceneHasTheHandObjectsAndCameraMount) {
  const LoadedScene scene = load_scene(default_scene_path());
  const mjModel& m = *scene.model;
  expect_hand_joints(m, "scene.xml");
  EXPECT_EQ(m.nu, static_cast<int>(kJointCount));
  EXPECT_DOUBLE_EQ(m.opt.timestep, 0.001);
  for (SimObject o : kCalibrationObjects) {
    EXPECT_GE(mj_name2id(&m, mjOBJ_BODY, std::string(object_name(o)).c_str()), 0) << object_name(o);
    EXPECT_GE(scene.index.object_geom(o), 0);
  }
  EXPECT_GE(scene.index.fisheye_site, 0);
  EXPECT_GE(mj_name2id(&m, mjOBJ_CAMERA, "fisheye"), 0);
  // The fisheye mount sits on the palm, so it moves with the hand.
  EXPECT_EQ(m.site_bodyid[scene.index.fisheye_site], mj_name2id(&m, mjOBJ_BODY, "palm"));
}

TEST(SimModel, RobotDynamicsMatchTheSceneDefaults) {
  const LoadedScene scene = load_scene(default_scene_path());
  const mjModel& m = *scene.model;
  const HandDynamics robot = robot_dynamics();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int a = scene.index.actuator[j];
    const int dof = scene.index.dof_adr[j];
    EXPECT_DOUBLE_EQ(m.actuator_gainprm[a * mjNGAIN], robot.joints[j].kp_nm_per_rad);
    EXPECT_DOUBLE_EQ(m.actuator_forcerange[2 * a + 1], robot.joints[j].effort_limit_nm);
    EXPECT_TRUE(m.actuator_forcelimited[a]);
    EXPECT_DOUBLE_EQ(m.dof_damping[dof], robot.joints[j].damping_nms_per_rad);
    EXPECT_DOUBLE_EQ(m.dof_frictionloss[dof], robot.joints[j].frictionloss_nm);
    EXPECT_DOUBLE_EQ(m.dof_armature[dof], robot.joints[j].armature_kgm2);
  }
  // The human hand is the compliant one, and stronger.
  const HandDynamics human = human_dynamics();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LT(human.joints[j].kp_nm_per_rad, robot.joints[j].kp_nm_per_rad);
    EXPECT_GT(human.joints[j].effort_limit_nm, robot.joints[j].effort_limit_nm);
    EXPECT_EQ(human.joints[j].backlash_rad, 0.0);
    EXPECT_GT(robot.joints[j].backlash_rad, 0.0);
  }
}

TEST(SimModel, ObjectsAreOrderedByContactSoftness) {
  const LoadedScene scene = load_scene(default_scene_path());
  const mjModel& m = *scene.model;
  auto timeconst = [&](SimObject o) { return m.geom_solref[2 * scene.index.object_geom(o)]; };
  auto dmax = [&](SimObject o) { return m.geom_solimp[5 * scene.index.object_geom(o) + 1]; };
  EXPECT_LT(timeconst(SimObject::RigidBlock), timeconst(SimObject::FoamCylinder));
  EXPECT_LT(timeconst(SimObject::RubberBall), timeconst(SimObject::FoamCylinder));
  EXPECT_LT(timeconst(SimObject::FoamCylinder), timeconst(SimObject::SpongeBlock));
  EXPECT_GT(dmax(SimObject::RigidBlock), dmax(SimObject::RubberBall));
  EXPECT_GT(dmax(SimObject::RubberBall), dmax(SimObject::FoamCylinder));
  EXPECT_GT(dmax(SimObject::FoamCylinder), dmax(SimObject::SpongeBlock));
}

TEST(SimModel, UrdfsLoadInMujocoWithTheSameTree) {
  const ModelPtr hand = load_mujoco_model(resources() / "hand" / "seedumi_hand.urdf");
  expect_hand_joints(*hand, "seedumi_hand.urdf");
  const ModelPtr exo = load_mujoco_model(resources() / "hand" / "seedumi_exo.urdf");
  expect_hand_joints(*exo, "seedumi_exo.urdf");
  EXPECT_GT(exo->nmesh, 10) << "the exo layer is drawn from our binary STL meshes";
  // Same parent/child structure: each joint's body has the same name in both.
  for (const auto& j : HandLayout::wuji().joints()) {
    const std::string name(j.name);
    const int a = hand->jnt_bodyid[mj_name2id(hand.get(), mjOBJ_JOINT, name.c_str())];
    const int b = exo->jnt_bodyid[mj_name2id(exo.get(), mjOBJ_JOINT, name.c_str())];
    EXPECT_STREQ(mj_id2name(hand.get(), mjOBJ_BODY, a), mj_id2name(exo.get(), mjOBJ_BODY, b))
        << name;
  }
}

TEST(SimModel, MeshesAreBinaryStl) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(resources() / "hand" / "meshes")) {
    if (entry.path().extension() != ".stl") continue;
    ++count;
    std::ifstream in(entry.path(), std::ios::binary);
    char header[84];
    ASSERT_TRUE(in.read(header, 84)) << entry.path();
    std::uint32_t triangles = 0;
    std::memcpy(&triangles, header + 80, 4);
    EXPECT_EQ(fs::file_size(entry.path()), 84u + 50u * triangles) << entry.path();
    EXPECT_NE(std::string(header, 5), "solid") << "ASCII STL does not load in MuJoCo 2.2.2";
  }
  EXPECT_GE(count, 16);
}

TEST(SimModelBadInput, MissingAndForeignFiles) {
  const fs::path dir = scratch("missing");
  EXPECT_NE(load_error(dir / "nope.xml").find("no such model file"), std::string::npos);
  write(dir / "scene.txt", "<mujoco/>");
  EXPECT_NE(load_error(dir / "scene.txt").find("not a model file"), std::string::npos);
}

TEST(SimModelBadInput, MalformedXmlCarriesMujocosMessage) {
  const fs::path dir = scratch("malformed");
  write(dir / "broken.xml", "<mujoco><worldbody><body name='a'></worldbody></mujoco>");
  const std::string e = load_error(dir / "broken.xml");
  EXPECT_NE(e.find("broken.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("MuJoCo could not load the model"), std::string::npos) << e;
  EXPECT_NE(e.find("XML"), std::string::npos) << "MuJoCo's own text: " << e;
  write(dir / "garbage.urdf", std::string("\x01\x02 not xml at all \xff", 20));
  EXPECT_FALSE(load_error(dir / "garbage.urdf").empty());
}

TEST(SimModelBadInput, MissingOrBrokenMesh) {
  const fs::path dir = scratch("mesh");
  const std::string scene =
      "<mujoco><asset><mesh name='m' file='part.stl'/></asset>"
      "<worldbody><geom type='mesh' mesh='m'/></worldbody></mujoco>";
  write(dir / "scene.xml", scene);
  std::string e = load_error(dir / "scene.xml");
  EXPECT_NE(e.find("part.stl"), std::string::npos) << e;
  write(dir / "part.stl", "solid part\n facet normal 0 0 1\n endsolid part\n");  // ASCII STL
  e = load_error(dir / "scene.xml");
  EXPECT_NE(e.find("MuJoCo could not load the model"), std::string::npos) << e;
  write(dir / "part.stl", std::string(84, '\0') + "truncated");  // binary header, bad size
  e = load_error(dir / "scene.xml");
  EXPECT_NE(e.find("MuJoCo could not load the model"), std::string::npos) << e;
}

TEST(SimModelBadInput, AValidModelThatIsNotTheRig) {
  const fs::path dir = scratch("foreign");
  write(dir / "pendulum.xml",
        "<mujoco><worldbody><body><joint name='hinge'/><geom "
        "size='0.1'/></body></worldbody></mujoco>");
  const std::string e = load_error(dir / "pendulum.xml");
  EXPECT_NE(e.find("scene has no joint 'thumb_cmc_flex'"), std::string::npos) << e;
}

TEST(SimModelBadInput, SceneWithWrongTimestep) {
  const fs::path dir = scratch("timestep");
  // The generated scene (objects in place, meshdir absolute) stands on its own.
  std::string text = scene_mjcf(default_scene_path());
  const auto at = text.find("timestep=\"0.001\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 16, "timestep=\"0.002\"");
  write(dir / "scene.xml", text);
  try {
    HandSim sim(dir / "scene.xml", robot_dynamics());
    FAIL() << "a 2 ms scene must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("1 kHz"), std::string::npos) << e.what();
  }
}

TEST(RigConfigBadInput, ClearErrorsNamingFileAndKey) {
  const fs::path path = "/etc/rig.json";
  auto error = [&](const std::string& text) {
    try {
      (void)parse_sim_rig_config(text, path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("{ \"seed\": 1, ").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error("[1, 2]").find("must be a JSON object"), std::string::npos);
  EXPECT_NE(error("{\"sed\": 1}").find("unknown key 'sed'"), std::string::npos);
  EXPECT_NE(error("{\"seed\": \"one\"}").find("seed"), std::string::npos);
  EXPECT_NE(error("{\"rig\": \"real\"}").find("not the simulated rig"), std::string::npos);
  EXPECT_NE(error("{\"schedule\": [{\"object\": \"brick\"}]}").find("unknown object 'brick'"),
            std::string::npos);
  EXPECT_NE(error("{\"schedule\": [{\"gesture\": \"wave\"}]}").find("unknown gesture"),
            std::string::npos);
  EXPECT_NE(error("{\"schedule\": [{\"object\": \"rubber_ball\", \"hold_s\": -1}]}").find("hold_s"),
            std::string::npos);
  EXPECT_NE(error("{\"pose_rate_hz\": 1e9}").find("pose_rate_hz"), std::string::npos);
  EXPECT_NE(error("{\"robot_drive\": \"joystick\"}").find("robot_drive"), std::string::npos);
  for (const std::string& e : {error("{\"sed\": 1}"), error("{ \"seed\": 1, ")}) {
    EXPECT_EQ(e.rfind("/etc/rig.json: ", 0), 0u) << e;
  }
  EXPECT_THROW((void)load_sim_rig_config("/nonexistent/rig.json"), ConfigError);
}

TEST(SimRigConfig, ParsesAScheduleAndResolvesTheSceneBesideTheFile) {
  const SimRigConfig c = parse_sim_rig_config(
      R"({"rig": "sim", "scene": "scenes/s.xml", "seed": 9, "robot_drive": "external",
          "schedule": [{"object": "rigid_block", "squeeze": 1.3, "grasp": "power"},
                       {"gesture": "spread", "duration_s": 2.0}],
          "arm": {"delay_s": 0.05}})",
      "/lab/rigs/rig.json");
  EXPECT_EQ(c.scene, fs::path("/lab/rigs/scenes/s.xml"));
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.drive, RobotDrive::External);
  ASSERT_EQ(c.schedule.size(), 2u);
  EXPECT_EQ(c.schedule[0].object, SimObject::RigidBlock);
  EXPECT_EQ(c.schedule[0].grasp.type, GraspType::Power);
  EXPECT_DOUBLE_EQ(c.schedule[0].grasp.squeeze, 1.3);
  EXPECT_EQ(c.schedule[1].kind, RigActivity::Kind::Gesture);
  EXPECT_EQ(c.schedule[1].gesture.gesture, Gesture::Spread);
  EXPECT_DOUBLE_EQ(c.arm.delay_s, 0.05);
}
