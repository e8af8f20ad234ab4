#include "drivers/sim/sim_objects.hpp"

#include "drivers/sim/object_catalog.hpp"

namespace seedumi {

std::string_view object_name(const SimObject& object) {
  return object.name();
}

std::optional<SimObject> object_from_name(std::string_view name) {
  if (name == SimObject::FreeSpace.name()) return SimObject::FreeSpace;
  if (name.empty() || name.size() > SimObject::kMaxNameLength) return std::nullopt;
  const ObjectCatalog catalog = default_object_catalog();
  if (const ObjectSpec* spec = catalog.find(SimObject(name))) return spec->object;
  return std::nullopt;
}

}  // namespace seedumi
