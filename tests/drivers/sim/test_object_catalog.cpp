// Objects described in data files: the shipped catalog, the scene generated
// from it, a lab's own object added by a file alone, and bad files refused
// with the file and the field named.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "drivers/sim/grasp_spread.hpp"
#include "drivers/sim/object_catalog.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test_object_catalog" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// A folder holding the scene template and the given object files.
fs::path scene_folder(const std::string& name, const std::vector<nlohmann::json>& objects) {
  const fs::path dir = scratch(name);
  std::ifstream in(default_scene_path());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path meshes = default_resources_dir() / "hand" / "meshes";
  const std::string key = "meshdir=\"../hand/meshes\"";
  text.replace(text.find(key), key.size(), "meshdir=\"" + meshes.string() + "\"");
  write(dir / "scene.xml", text);
  fs::create_directories(dir / "objects");
  for (const auto& o : objects)
    write(dir / "objects" / (o.at("name").get<std::string>() + ".json"), o.dump(2));
  return dir;
}

nlohmann::json mug() {
  return {{"name", "test_mug"},
          {"shape", "cylinder"},
          {"size_m", {0.028, 0.045}},
          {"position_m", {0.45, 0.0, 0.028}},
          {"orientation_wxyz", {0.707107, 0.707107, 0.0, 0.0}},
          {"palm_offset_m", {0.055, -0.005, -0.043}},
          {"contact", {{"solref", {0.03, 1.0}}, {"solimp", {0.4, 0.45, 0.004}}}},
          {"grasps", {{{"type", "power"}}, {{"type", "spherical"}, {"squeeze", {0.8, 1.2}}}}}};
}

std::string error_of(const fs::path& file) {
  try {
    (void)load_object_spec(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ObjectCatalog, ShipsTheCalibrationSetAndTwoObjectsOutsideIt) {
  const ObjectCatalog catalog = default_object_catalog();
  std::vector<SimObject> expected(kCalibrationObjects.begin(), kCalibrationObjects.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(calibration_objects(catalog), expected);
  for (const char* name : {"screwdriver_handle", "soft_pad"}) {
    const ObjectSpec& spec = catalog.at(SimObject(name));
    EXPECT_FALSE(spec.calibration) << name;
    EXPECT_EQ(object_from_name(name), SimObject(name));
  }
  const ObjectSpec& handle = catalog.at(SimObject("screwdriver_handle"));
  EXPECT_EQ(handle.shape, ObjectShape::Cylinder);
  EXPECT_DOUBLE_EQ(handle.size_m[0], 0.015);
  EXPECT_DOUBLE_EQ(2.0 * handle.size_m[1], 0.12);
  // The pad is the softest object of all.
  const ObjectSpec& pad = catalog.at(SimObject("soft_pad"));
  for (const ObjectSpec& o : catalog.objects) {
    EXPECT_GE(o.grasps.size(), 2u) << o.object.name();
    if (!(o.object == pad.object)) EXPECT_GT(pad.solref[0], o.solref[0]) << o.object.name();
  }
  EXPECT_FALSE(object_from_name("teapot"));
  EXPECT_EQ(object_from_name("free_space"), SimObject::FreeSpace);
}

TEST(ObjectCatalog, FixedGraspsAreTheFirstListedType) {
  EXPECT_EQ(grasp_type_for(SimObject::RigidBlock), GraspType::TripodPrecision);
  EXPECT_EQ(grasp_type_for(SimObject::MarkerPen), GraspType::Pinch);
  EXPECT_EQ(grasp_type_for(SimObject::RubberBall), GraspType::Spherical);
  EXPECT_EQ(grasp_type_for(SimObject::FoamCylinder), GraspType::Power);
  EXPECT_EQ(grasp_type_for(SimObject::SpongeBlock), GraspType::LateralPalmar);
  EXPECT_EQ(grasp_type_for(SimObject::FreeSpace), GraspType::Spherical);
}

TEST(ObjectCatalog, TheSceneIsGeneratedFromTheFiles) {
  const ObjectCatalog catalog = default_object_catalog();
  const LoadedScene scene = load_scene(default_scene_path());
  ASSERT_EQ(scene.index.objects.size(), catalog.objects.size());
  const mjModel& m = *scene.model;
  for (const ObjectSpec& spec : catalog.objects) {
    const int geom = scene.index.object_geom(spec.object);
    ASSERT_GE(geom, 0) << spec.object.name();
    EXPECT_DOUBLE_EQ(m.geom_solref[2 * geom], spec.solref[0]) << spec.object.name();
    EXPECT_NEAR(m.geom_size[3 * geom], spec.size_m[0], 1e-12) << spec.object.name();
  }
}

TEST(ObjectCatalog, EveryGraspTypeOfEveryObjectMakesContact) {
  SimHuman human;
  for (const ObjectSpec& spec : default_object_catalog().objects) {
    for (const GraspOption& option : spec.grasps) {
      GraspIntent intent = object_intent(spec, GraspVariety::Randomised);
      intent.grasp_types = {option};
      const GraspSpread s = grasp_spread(run_grasps(human, intent, spec.object, 1, 2));
      const std::string what =
          std::string(spec.object.name()) + " " + std::string(grasp_type_name(option.type));
      EXPECT_EQ(s.no_contact_fraction, 0.0) << what;
      EXPECT_EQ(s.two_finger_fraction, 1.0) << what;
      EXPECT_GT(s.onset_min_s, intent.approach_s * 0.5) << what;  // not in contact from the start
    }
  }
}

TEST(ObjectCatalog, ALabsObjectFileAloneAddsAGraspableObject) {
  const fs::path dir = scene_folder("lab_object", {mug()});
  SimHumanConfig config;
  config.scene = dir / "scene.xml";
  SimHuman human(config);
  const ObjectSpec spec = load_object_catalog(dir / "objects").at(SimObject("test_mug"));
  EXPECT_EQ(spec.grasps[1].squeeze_min, 0.8);
  ASSERT_EQ(human.hand().index().objects.size(), 1u);
  for (const GraspVariety v : {GraspVariety::Fixed, GraspVariety::Randomised}) {
    const GraspSpread s =
        grasp_spread(run_grasps(human, object_intent(spec, v), spec.object, 1, 3));
    EXPECT_EQ(s.no_contact_fraction, 0.0) << grasp_variety_name(v);
    EXPECT_EQ(s.two_finger_fraction, 1.0) << grasp_variety_name(v);
  }
  // An object the scene lacks is named, not silently free space.
  try {
    human.hand().set_object(SimObject::RubberBall);
    FAIL() << "the lab scene has no rubber ball";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rubber_ball"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test_mug"), std::string::npos) << e.what();
  }
}

TEST(ObjectCatalogBadInput, ErrorsNameTheFileAndTheField) {
  const fs::path dir = scratch("bad");
  struct Case {
    std::string file;
    nlohmann::json object;
    std::string field;
  };
  auto without = [](const char* key) {
    nlohmann::json o = mug();
    o.erase(key);
    return o;
  };
  auto with = [](const char* key, nlohmann::json value) {
    nlohmann::json o = mug();
    o[key] = std::move(value);
    return o;
  };
  nlohmann::json bad_grasp = mug();
  bad_grasp["grasps"][1]["type"] = "claw";
  nlohmann::json bad_squeeze = mug();
  bad_squeeze["grasps"][0]["squeeze"] = {1.3, 0.7};
  nlohmann::json bad_solref = mug();
  bad_solref["contact"]["solref"] = {0.03};
  const std::vector<Case> cases{
      {"no_shape.json", without("shape"), "shape: missing"},
      {"no_grasps.json", without("grasps"), "grasps: missing"},
      {"empty_grasps.json", with("grasps", nlohmann::json::array()), "grasps: must be"},
      {"shape.json", with("shape", "torus"), "shape: must be box, sphere or cylinder"},
      {"size.json", with("size_m", {0.02, 0.02, 0.02}), "size_m: must be an array of 2"},
      {"negative.json", with("size_m", {-0.02, 0.04}), "size_m[0]: must be within"},
      {"name.json", with("name", "Big Mug"), "name: 'Big Mug'"},
      {"unknown.json", with("colour", "red"), "colour: unknown field"},
      {"calibration.json", with("calibration", "yes"), "calibration: must be true or false"},
      {"quat.json", with("orientation_wxyz", {1.0, 1.0, 0.0, 0.0}),
       "orientation_wxyz: must be a unit"},
      {"grasp.json", bad_grasp, "grasps[1].type: must be one of"},
      {"squeeze.json", bad_squeeze, "grasps[0].squeeze: the first value"},
      {"solref.json", bad_solref, "contact.solref: must be an array of 2"},
  };
  for (const Case& c : cases) {
    write(dir / c.file, c.object.dump());
    const std::string e = error_of(dir / c.file);
    EXPECT_NE(e.find((dir / c.file).string()), std::string::npos) << c.file << ": " << e;
    EXPECT_NE(e.find(c.field), std::string::npos) << c.file << ": " << e;
  }
  write(dir / "broken.json", "{\"name\": ");
  EXPECT_NE(error_of(dir / "broken.json").find("broken.json: not valid JSON"), std::string::npos);
}

TEST(ObjectCatalogBadInput, TwoFilesForOneObjectAndBadFilesStopTheSceneLoad) {
  const fs::path dir = scene_folder("twins", {mug()});
  write(dir / "objects" / "copy.json", mug().dump());
  try {
    (void)load_object_catalog(dir / "objects");
    FAIL() << "two files name test_mug";
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("test_mug.json: name: 'test_mug' is already the object of"),
        std::string::npos)
        << e.what();
  }
  fs::remove(dir / "objects" / "copy.json");
  nlohmann::json bad = mug();
  bad.erase("palm_offset_m");
  write(dir / "objects" / "test_mug.json", bad.dump());
  try {
    (void)load_scene(dir / "scene.xml");
    FAIL() << "the scene's object file is broken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test_mug.json: palm_offset_m: missing"),
              std::string::npos)
        << e.what();
  }
}
