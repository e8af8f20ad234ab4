#include "drivers/sim/object_catalog.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.hpp"
#include "drivers/sim/mujoco_model.hpp"

namespace seedumi {
namespace {

using json = nlohmann::json;

constexpr std::array<std::string_view, 3> kShapeNames{"box", "sphere", "cylinder"};

// Reads one object file, naming the file and the field in every error.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ConfigError(file_.string() + ": " + field + ": " + what);
  }

  const json& need(const json& o, const char* key) const {
    if (!o.contains(key)) fail(key, "missing");
    return o.at(key);
  }

  double number(const json& v, const std::string& field, double lo, double hi) const {
    if (!v.is_number()) fail(field, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(field, "must be within [" + fmt(lo) + ", " + fmt(hi) + "], is " + fmt(x));
    return x;
  }

  std::vector<double> numbers(const json& v, const std::string& field, std::size_t n_min,
                              std::size_t n_max, double lo, double hi) const {
    if (!v.is_array() || v.size() < n_min || v.size() > n_max)
      fail(field, n_min == n_max ? "must be an array of " + std::to_string(n_min) + " numbers"
                                 : "must be an array of " + std::to_string(n_min) + " to " +
                                       std::to_string(n_max) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], field + "[" + std::to_string(i) + "]", lo, hi));
    return out;
  }

  template <std::size_t N>
  std::array<double, N> fixed(const json& v, const std::string& field, double lo, double hi) const {
    const auto xs = numbers(v, field, N, N, lo, hi);
    std::array<double, N> out{};
    std::copy(xs.begin(), xs.end(), out.begin());
    return out;
  }

  void only(const json& o, const std::string& where,
            std::initializer_list<const char*> keys) const {
    if (!o.is_object()) fail(where, "must be a JSON object");
    for (const auto& [key, value] : o.items()) {
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; }))
        fail(where.empty() ? key : where + "." + key, "unknown field");
    }
  }

 private:
  static std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }
  std::filesystem::path file_;
};

void check_name(const Reader& r, const std::string& name) {
  if (name.empty() || name.size() > SimObject::kMaxNameLength)
    r.fail("name", "must be 1 to " + std::to_string(SimObject::kMaxNameLength) + " characters");
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
      r.fail("name",
             "'" + name + "': only a-z, 0-9 and _ (it names MuJoCo bodies and catalog rows)");
  }
  if (name == SimObject::FreeSpace.name()) r.fail("name", "'free_space' is not an object");
}

std::vector<GraspOption> read_grasps(const Reader& r, const json& v) {
  if (!v.is_array() || v.empty()) r.fail("grasps", "must be a non-empty array");
  std::vector<GraspOption> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = "grasps[" + std::to_string(i) + "]";
    r.only(v[i], where, {"type", "squeeze"});
    const json& t = r.need(v[i], "type");
    const auto type = t.is_string() ? grasp_type_from_name(t.get<std::string>()) : std::nullopt;
    if (!type)
      r.fail(where + ".type",
             "must be one of power, tripod_precision, pinch, spherical, lateral_palmar");
    GraspOption g{*type};
    if (v[i].contains("squeeze")) {
      const auto sq = r.fixed<2>(v[i].at("squeeze"), where + ".squeeze", 0.0, 3.0);
      if (sq[0] > sq[1]) r.fail(where + ".squeeze", "the first value must not exceed the second");
      g.squeeze_min = sq[0];
      g.squeeze_max = sq[1];
    }
    out.push_back(g);
  }
  return out;
}

void read_shape(const Reader& r, const json& root, ObjectSpec& spec) {
  const json& shape = r.need(root, "shape");
  const auto it = std::find(kShapeNames.begin(), kShapeNames.end(),
                            shape.is_string() ? shape.get<std::string>() : std::string());
  if (it == kShapeNames.end()) r.fail("shape", "must be box, sphere or cylinder");
  spec.shape = static_cast<ObjectShape>(it - kShapeNames.begin());
  const std::size_t n =
      spec.shape == ObjectShape::Box ? 3 : (spec.shape == ObjectShape::Sphere ? 1 : 2);
  spec.size_m = r.numbers(r.need(root, "size_m"), "size_m", n, n, 0.001, 0.3);
}

void read_contact(const Reader& r, const json& c, ObjectSpec& spec) {
  r.only(c, "contact", {"solref", "solimp"});
  if (c.contains("solref")) spec.solref = r.fixed<2>(c.at("solref"), "contact.solref", 0.001, 1.0);
  if (c.contains("solimp")) {
    spec.solimp = r.fixed<3>(c.at("solimp"), "contact.solimp", 0.0, 0.9999);
    if (spec.solimp[0] > spec.solimp[1]) r.fail("contact.solimp", "dmin must not exceed dmax");
  }
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x + 0.0;
  return s.str();
}

template <typename C>
std::string fmt_all(const C& xs) {
  std::string out;
  for (double x : xs) out += (out.empty() ? "" : " ") + fmt(x);
  return out;
}

}  // namespace

std::string_view object_shape_name(ObjectShape shape) {
  return kShapeNames.at(static_cast<std::size_t>(shape));
}

ObjectSpec load_object_spec(const std::filesystem::path& file) {
  const Reader r(file);
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open the object file");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    throw ConfigError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  r.only(root, "",
         {"name", "calibration", "shape", "size_m", "rgba", "position_m", "orientation_wxyz",
          "stand_m", "palm_offset_m", "pose_range", "contact", "grasps", "notes"});
  ObjectSpec spec;
  spec.file = file;
  const json& name = r.need(root, "name");
  if (!name.is_string()) r.fail("name", "must be a string");
  check_name(r, name.get<std::string>());
  spec.object = SimObject(name.get<std::string>());
  if (root.contains("calibration")) {
    if (!root.at("calibration").is_boolean()) r.fail("calibration", "must be true or false");
    spec.calibration = root.at("calibration").get<bool>();
  }
  read_shape(r, root, spec);
  if (root.contains("rgba")) spec.rgba = r.fixed<4>(root.at("rgba"), "rgba", 0.0, 1.0);
  spec.position_m = r.fixed<3>(r.need(root, "position_m"), "position_m", -2.0, 2.0);
  if (root.contains("orientation_wxyz")) {
    spec.orientation_wxyz = r.fixed<4>(root.at("orientation_wxyz"), "orientation_wxyz", -1.0, 1.0);
    double n = 0.0;
    for (double q : spec.orientation_wxyz) n += q * q;
    if (std::abs(std::sqrt(n) - 1.0) > 1e-3)
      r.fail("orientation_wxyz", "must be a unit quaternion");
  }
  if (root.contains("stand_m")) spec.stand_m = r.number(root.at("stand_m"), "stand_m", 0.0, 0.5);
  spec.palm_offset_m = r.fixed<3>(r.need(root, "palm_offset_m"), "palm_offset_m", -0.2, 0.2);
  if (root.contains("pose_range")) {
    const json& p = root.at("pose_range");
    r.only(p, "pose_range", {"position_m", "angle_rad"});
    if (p.contains("position_m"))
      spec.pose_range_m = r.number(p.at("position_m"), "pose_range.position_m", 0.0, 0.02);
    if (p.contains("angle_rad"))
      spec.pose_range_rad = r.number(p.at("angle_rad"), "pose_range.angle_rad", 0.0, 0.35);
  }
  if (root.contains("contact")) read_contact(r, root.at("contact"), spec);
  spec.grasps = read_grasps(r, r.need(root, "grasps"));
  return spec;
}

ObjectCatalog load_object_catalog(const std::filesystem::path& folder) {
  ObjectCatalog catalog;
  catalog.folder = folder;
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw ConfigError(folder.string() + ": no object folder (resources/sim/objects/<name>.json)");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    ObjectSpec spec = load_object_spec(file);
    if (const ObjectSpec* twin = catalog.find(spec.object))
      throw ConfigError(file.string() + ": name: '" + std::string(spec.object.name()) +
                        "' is already the object of " + twin->file.string());
    catalog.objects.push_back(std::move(spec));
  }
  std::sort(catalog.objects.begin(), catalog.objects.end(),
            [](const ObjectSpec& a, const ObjectSpec& b) { return a.object < b.object; });
  return catalog;
}

const ObjectSpec* ObjectCatalog::find(const SimObject& object) const {
  for (const ObjectSpec& spec : objects) {
    if (spec.object == object) return &spec;
  }
  return nullptr;
}

const ObjectSpec& ObjectCatalog::at(const SimObject& object) const {
  if (const ObjectSpec* spec = find(object)) return *spec;
  std::string known;
  for (const ObjectSpec& spec : objects) known += " " + std::string(spec.object.name());
  throw ConfigError(folder.string() + ": no object file names '" + std::string(object.name()) +
                    "' (objects:" + known + ")");
}

std::filesystem::path default_objects_dir() {
  return default_resources_dir() / "sim" / "objects";
}

ObjectCatalog default_object_catalog() {
  return load_object_catalog(default_objects_dir());
}

std::vector<SimObject> calibration_objects(const ObjectCatalog& catalog) {
  std::vector<SimObject> out;
  for (const ObjectSpec& spec : catalog.objects) {
    if (spec.calibration) out.push_back(spec.object);
  }
  return out;
}

std::string object_bodies_mjcf(const ObjectCatalog& catalog) {
  std::string s;
  for (const ObjectSpec& o : catalog.objects) {
    const std::string name(o.object.name());
    s += "    <body name=\"" + name + "\" pos=\"" + fmt_all(o.position_m) + "\">\n";
    s += "      <geom name=\"" + name + "\" class=\"object\" type=\"" +
         std::string(object_shape_name(o.shape)) + "\" size=\"" + fmt_all(o.size_m) + "\" quat=\"" +
         fmt_all(o.orientation_wxyz) + "\" solref=\"" + fmt_all(o.solref) + "\" solimp=\"" +
         fmt_all(o.solimp) + " 0.5 2\" rgba=\"" + fmt_all(o.rgba) + "\"/>\n";
    if (o.stand_m > 0.0) {
      // A post under the object (scenery: the hand passes through it).
      const double below = o.shape == ObjectShape::Box ? o.size_m[2] : o.size_m[0];
      s += "      <geom class=\"scenery\" type=\"cylinder\" size=\"0.004 " + fmt(o.stand_m / 2) +
           "\" pos=\"0 0 " + fmt(-o.stand_m / 2 - below) + "\" rgba=\"0.3 0.3 0.3 1\"/>\n";
    }
    const std::array<double, 3> site{-o.palm_offset_m[0], -o.palm_offset_m[1], -o.palm_offset_m[2]};
    s += "      <site name=\"grasp_" + name + "\" pos=\"" + fmt_all(site) +
         "\" size=\"0.003\"/>\n    </body>\n";
  }
  return s;
}

GraspIntent object_intent(const ObjectSpec& spec, GraspVariety variety) {
  GraspIntent intent;
  intent.type = spec.grasps.front().type;
  if (variety == GraspVariety::Fixed) return intent;
  intent.variety = GraspVariety::Randomised;
  intent.grasp_types = spec.grasps;
  intent.ranges.approach_offset_m = spec.pose_range_m;
  intent.ranges.approach_angle_rad = spec.pose_range_rad;
  return intent;
}

GraspType grasp_type_for(SimObject object) {
  if (object == SimObject::FreeSpace)
    return GraspType::Spherical;  // the ball's, closing on nothing
  return default_object_catalog().at(object).grasps.front().type;
}

GraspIntent default_intent(SimObject object) {
  GraspIntent intent;
  intent.type = grasp_type_for(object);
  return intent;
}

std::vector<GraspOption> grasp_types_for(SimObject object) {
  if (object == SimObject::FreeSpace) return {GraspOption{GraspType::Spherical}};
  return default_object_catalog().at(object).grasps;
}

GraspIntent randomised_intent(SimObject object) {
  if (object == SimObject::FreeSpace) {
    GraspIntent intent = default_intent(object);
    intent.variety = GraspVariety::Randomised;
    return intent;
  }
  return object_intent(default_object_catalog().at(object), GraspVariety::Randomised);
}

}  // namespace seedumi
