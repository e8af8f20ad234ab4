#pragma once
// The objects the simulated hands work on, named as the catalog seeds name
// them. An object is its name: what it is (shape, size, softness, pose,
// grasp types) lives in resources/sim/objects/<name>.json (object_catalog.hpp),
// so a lab adds one without code. The five calibration objects of paper
// section 5.1 and free space (no object within reach) have constants here.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace seedumi {

class SimObject {
 public:
  static constexpr std::size_t kMaxNameLength = 47;
  constexpr SimObject() : SimObject("free_space") {}
  // Names longer than kMaxNameLength are cut (object files refuse them).
  constexpr explicit SimObject(std::string_view name) {
    const std::size_t n = std::min(name.size(), kMaxNameLength);
    for (std::size_t i = 0; i < n; ++i) name_[i] = name[i];
    size_ = static_cast<std::uint8_t>(n);
  }
  constexpr std::string_view name() const { return {name_.data(), size_}; }
  friend constexpr bool operator==(const SimObject& a, const SimObject& b) {
    return a.name() == b.name();
  }
  friend constexpr bool operator<(const SimObject& a, const SimObject& b) {
    return a.name() < b.name();
  }

  static const SimObject FreeSpace;
  static const SimObject RigidBlock;
  static const SimObject MarkerPen;
  static const SimObject RubberBall;
  static const SimObject FoamCylinder;
  static const SimObject SpongeBlock;

 private:
  std::array<char, kMaxNameLength> name_{};
  std::uint8_t size_ = 0;
};

inline constexpr SimObject SimObject::FreeSpace{"free_space"};
inline constexpr SimObject SimObject::RigidBlock{"rigid_block"};
inline constexpr SimObject SimObject::MarkerPen{"marker_pen"};
inline constexpr SimObject SimObject::RubberBall{"rubber_ball"};
inline constexpr SimObject SimObject::FoamCylinder{"foam_cylinder"};
inline constexpr SimObject SimObject::SpongeBlock{"sponge_block"};

// The shipped calibration set (resources/sim/objects/ marks each file
// "calibration": true). calibration_objects(catalog) gives a lab's own set.
inline constexpr std::array<SimObject, 5> kCalibrationObjects{
    SimObject::RigidBlock, SimObject::MarkerPen, SimObject::RubberBall, SimObject::FoamCylinder,
    SimObject::SpongeBlock};

// "free_space", "rigid_block", ...
std::string_view object_name(const SimObject& object);
// free_space, or an object of the default catalog (resources/sim/objects/,
// read on each call); nullopt for any other name.
std::optional<SimObject> object_from_name(std::string_view name);

}  // namespace seedumi
