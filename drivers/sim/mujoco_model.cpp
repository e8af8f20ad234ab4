#include "drivers/sim/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "drivers/sim/object_catalog.hpp"

namespace seedumi {
namespace {

// MuJoCo's default error handler prints and exits (older builds wait for
// Enter); ours throws so the caller can report and carry on. MuJoCo is built
// with unwind tables, and a model whose step failed is reset or dropped.
void throw_mujoco_error(const char* message) {
  throw Error(std::string("MuJoCo: ") + message);
}

// The default warning handler also appends to MUJOCO_LOG.TXT in the working
// directory; warnings go to stderr instead, and the simulations watch
// mjData::warning counters themselves.
void print_mujoco_warning(const char* message) {
  std::cerr << "MuJoCo warning: " << message << "\n";
}

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

int find(const mjModel& m, int type, const std::string& name) {
  return mj_name2id(&m, type, name.c_str());
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read the model file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A template's objects come from <its folder>/objects; its relative meshdir
// is made absolute, since the expanded text compiles from a temporary file.
std::optional<std::string> expand_template(const std::filesystem::path& path) {
  std::string text = read_text(path);
  const std::size_t at = text.find(kObjectsMarker);
  if (at == std::string::npos) return std::nullopt;
  const ObjectCatalog catalog = load_object_catalog(path.parent_path() / "objects");
  text.replace(
      at, kObjectsMarker.size(),
      "<!-- objects of " + catalog.folder.string() + " -->\n" + object_bodies_mjcf(catalog));
  const std::string key = "meshdir=\"";
  if (const std::size_t m = text.find(key); m != std::string::npos) {
    const std::size_t start = m + key.size();
    const std::size_t end = text.find('"', start);
    const std::filesystem::path dir = text.substr(start, end - start);
    if (dir.is_relative()) {
      const auto absolute = std::filesystem::absolute(path.parent_path() / dir).lexically_normal();
      text.replace(start, end - start, absolute.string());
    }
  }
  return text;
}

// The expanded scene in a temporary file for mj_loadXML, removed afterwards.
class GeneratedFile {
 public:
  GeneratedFile(const std::filesystem::path& source, const std::string& text) {
    std::random_device rd;
    const auto tag = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
    path_ = std::filesystem::temp_directory_path() /
            ("seedumi-" + source.stem().string() + "-" + std::to_string(tag) + ".xml");
    std::ofstream out(path_, std::ios::binary);
    out << text;
    if (!out)
      throw ConfigError(source.string() + ": cannot write the generated scene to " +
                        path_.string());
  }
  ~GeneratedFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  GeneratedFile(const GeneratedFile&) = delete;
  GeneratedFile& operator=(const GeneratedFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

std::string scene_mjcf(const std::filesystem::path& path) {
  if (auto text = expand_template(path)) return *text;
  return read_text(path);
}

void install_mujoco_handlers() {
  static std::once_flag once;  // MuJoCo's handlers are process-wide by design
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = print_mujoco_warning;
  });
}

std::filesystem::path default_resources_dir() {
  if (const char* env = std::getenv("SEEDUMI_RESOURCES"); env && *env) return env;
  return SEEDUMI_RESOURCES_DIR;
}

std::filesystem::path default_scene_path() {
  return default_resources_dir() / "sim" / "scene.xml";
}

void ModelDeleter::operator()(mjModel* m) const {
  mj_deleteModel(m);
}
void DataDeleter::operator()(mjData* d) const {
  mj_deleteData(d);
}

ModelPtr load_mujoco_model(const std::filesystem::path& path) {
  install_mujoco_handlers();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path.string() + ": no such model file");
  }
  const std::string ext = lowercase_extension(path);
  if (ext != ".xml" && ext != ".urdf" && ext != ".mjcf") {
    throw ConfigError(path.string() + ": not a model file (expected .xml, .mjcf or .urdf)");
  }
  char error[1024] = {0};
  mjModel* model = nullptr;
  const std::optional<std::string> expanded = ext == ".urdf" ? std::nullopt : expand_template(path);
  std::optional<GeneratedFile> generated;
  if (expanded) generated.emplace(path, *expanded);
  const std::string load_path = generated ? generated->path().string() : path.string();
  try {
    model = mj_loadXML(load_path.c_str(), nullptr, error, sizeof error);
  } catch (const Error& e) {
    throw ConfigError(path.string() + ": " + e.what());
  }
  if (!model) {
    std::string text = error[0] ? error : "MuJoCo gave no reason";
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    // One line: MuJoCo splits its message over several.
    for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) {
      text.replace(at, 1, "; ");
    }
    throw ConfigError(path.string() + ": MuJoCo could not load the model: " + text);
  }
  return ModelPtr(model);
}

SceneIndex index_scene(const mjModel& m, const std::filesystem::path& path) {
  const std::string where = path.string() + ": ";
  const auto& hand = HandLayout::wuji();
  SceneIndex idx;
  idx.body_finger.assign(static_cast<std::size_t>(m.nbody), -1);
  idx.body_joint.assign(static_cast<std::size_t>(m.nbody), -1);
  std::vector<int> joint_of_body(static_cast<std::size_t>(m.nbody), -1);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::string name(hand.joint(j).name);
    const int jid = find(m, mjOBJ_JOINT, name);
    if (jid < 0) throw ConfigError(where + "scene has no joint '" + name + "'");
    if (m.jnt_type[jid] != mjJNT_HINGE)
      throw ConfigError(where + "joint '" + name + "' is not a hinge");
    const auto lim = hand.joint(j).limits;
    if (!m.jnt_limited[jid] || std::abs(m.jnt_range[2 * jid] - lim.lower_rad) > 1e-6 ||
        std::abs(m.jnt_range[2 * jid + 1] - lim.upper_rad) > 1e-6) {
      throw ConfigError(where + "joint '" + name + "' range differs from the hand layout's limits");
    }
    const int aid = find(m, mjOBJ_ACTUATOR, name);
    if (aid < 0) throw ConfigError(where + "scene has no actuator '" + name + "'");
    if (m.actuator_trntype[aid] != mjTRN_JOINT || m.actuator_trnid[2 * aid] != jid ||
        m.actuator_gaintype[aid] != mjGAIN_FIXED || m.actuator_biastype[aid] != mjBIAS_AFFINE) {
      throw ConfigError(where + "actuator '" + name + "' is not a position servo on joint '" +
                        name + "'");
    }
    idx.joint_id[j] = jid;
    idx.qpos_adr[j] = m.jnt_qposadr[jid];
    idx.dof_adr[j] = m.jnt_dofadr[jid];
    idx.actuator[j] = aid;
    joint_of_body[static_cast<std::size_t>(m.jnt_bodyid[jid])] = static_cast<int>(j);
  }
  // MuJoCo orders bodies parents first, so one pass inherits finger and joint.
  for (int b = 1; b < m.nbody; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    const auto parent = static_cast<std::size_t>(m.body_parentid[b]);
    if (joint_of_body[ub] >= 0) {
      idx.body_joint[ub] = joint_of_body[ub];
      idx.body_finger[ub] =
          static_cast<int>(hand.joint(static_cast<std::size_t>(joint_of_body[ub])).finger);
    } else {
      idx.body_joint[ub] = idx.body_joint[parent];
      idx.body_finger[ub] = idx.body_finger[parent];
    }
  }
  // Objects: each site grasp_<name> (but grasp_free) with its geom <name>.
  // A task scene (resources/sim/task-*.xml) has none: every object then
  // stands for free space.
  idx.free_site = find(m, mjOBJ_SITE, "grasp_free");
  if (idx.free_site < 0) throw ConfigError(where + "scene has no free-space site 'grasp_free'");
  for (int site = 0; site < m.nsite; ++site) {
    const char* raw = mj_id2name(&m, mjOBJ_SITE, site);
    const std::string site_name = raw ? raw : "";
    if (site_name.rfind("grasp_", 0) != 0 || site == idx.free_site) continue;
    const std::string name = site_name.substr(6);
    const int geom = find(m, mjOBJ_GEOM, name);
    if (geom < 0)
      throw ConfigError(where + "grasp site '" + site_name + "' has no object geom '" + name + "'");
    if (name.size() > SimObject::kMaxNameLength)
      throw ConfigError(where + "object name '" + name + "' is too long");
    idx.objects.push_back({SimObject(name), geom, site});
  }
  const int mount = find(m, mjOBJ_BODY, "hand_mount");
  if (mount < 0 || m.body_mocapid[mount] < 0) {
    throw ConfigError(where + "scene has no mocap body 'hand_mount' carrying the hand");
  }
  idx.mocap = m.body_mocapid[mount];
  idx.palm_body = find(m, mjOBJ_BODY, "palm");
  if (idx.palm_body < 0) throw ConfigError(where + "scene has no body 'palm'");
  if (m.body_parentid[idx.palm_body] != mount) {
    const int jnt = m.body_jntadr[idx.palm_body];
    if (jnt < 0 || m.jnt_type[jnt] != mjJNT_FREE)
      throw ConfigError(where + "body 'palm' is neither under 'hand_mount' nor a free body");
    idx.hand_float_qpos = m.jnt_qposadr[jnt];
    idx.hand_float_dof = m.jnt_dofadr[jnt];
  }
  idx.fisheye_site = find(m, mjOBJ_SITE, "fisheye_mount");
  if (idx.fisheye_site < 0) throw ConfigError(where + "scene has no site 'fisheye_mount'");
  return idx;
}

int SceneIndex::object_geom(const SimObject& object) const {
  for (const ObjectEntry& e : objects) {
    if (e.object == object) return e.geom;
  }
  return -1;
}

int SceneIndex::grasp_site(const SimObject& object) const {
  if (object == SimObject::FreeSpace || task_scene()) return free_site;
  for (const ObjectEntry& e : objects) {
    if (e.object == object) return e.grasp_site;
  }
  std::string known;
  for (const ObjectEntry& e : objects) known += " " + std::string(e.object.name());
  throw ConfigError("the scene has no object '" + std::string(object.name()) +
                    "' (objects:" + known + ")");
}

LoadedScene load_scene(const std::filesystem::path& path) {
  LoadedScene scene;
  scene.path = path;
  scene.model = load_mujoco_model(path);
  scene.index = index_scene(*scene.model, path);
  scene.data = DataPtr(mj_makeData(scene.model.get()));
  if (!scene.data)
    throw ConfigError(path.string() + ": MuJoCo could not allocate the simulation data");
  return scene;
}

}  // namespace seedumi
