#pragma once
// Objects described in data files: resources/sim/objects/<name>.json gives
// an object's shape, size, colour, nominal pose and the range a Randomised
// grasp moves it within, its contact softness, the grasp types it can be
// held with (with their squeeze ranges, the first one the Fixed grasp), and
// whether it belongs to the calibration set. The calibration scene is
// generated from them when it loads (mujoco_model.cpp), so a lab adds an
// object by adding a file. A bad file gives a ConfigError naming the file
// and the field. docs/SIMULATION.md describes the format.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {

enum class ObjectShape : std::uint8_t { Box = 0, Sphere, Cylinder };
std::string_view object_shape_name(ObjectShape shape);

struct ObjectSpec {
  std::filesystem::path file;
  SimObject object;
  bool calibration = false;
  ObjectShape shape = ObjectShape::Box;
  std::vector<double>
      size_m;  // MuJoCo half-sizes: box 3, sphere 1, cylinder 2 (radius, half-length)
  std::array<double, 4> rgba{0.6, 0.6, 0.6, 1.0};
  std::array<double, 3> position_m{};                          // nominal centre, world frame
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};  // of the geom
  double stand_m = 0.0;  // height of a post under the object (0: none)
  // The object's centre in the palm frame at its grasp: where the hand goes.
  std::array<double, 3> palm_offset_m{};
  double pose_range_m = 0.004;                     // Randomised: per axis
  double pose_range_rad = 0.052;                   // Randomised: per axis
  std::array<double, 2> solref{0.02, 1.0};         // time constant, damping ratio
  std::array<double, 3> solimp{0.55, 0.6, 0.002};  // dmin, dmax, width
  std::vector<GraspOption> grasps;                 // at least one; the first is the Fixed grasp
};

struct ObjectCatalog {
  std::filesystem::path folder;
  std::vector<ObjectSpec> objects;  // sorted by name
  const ObjectSpec* find(const SimObject& object) const;
  const ObjectSpec& at(const SimObject& object) const;  // ConfigError naming the object
};

// One file. Throws ConfigError("<file>: <field>: <what is wrong>").
ObjectSpec load_object_spec(const std::filesystem::path& file);
// Every *.json in the folder; two files naming one object are refused.
ObjectCatalog load_object_catalog(const std::filesystem::path& folder);
std::filesystem::path default_objects_dir();  // resources/sim/objects
ObjectCatalog default_object_catalog();

std::vector<SimObject> calibration_objects(const ObjectCatalog& catalog);
// The catalog's object bodies as MJCF (geom class "object", site grasp_<name>).
std::string object_bodies_mjcf(const ObjectCatalog& catalog);

// An object's intents: the Fixed grasp (its first type), or Randomised over
// all its grasp types within its pose range.
GraspIntent object_intent(const ObjectSpec& spec, GraspVariety variety);

}  // namespace seedumi
