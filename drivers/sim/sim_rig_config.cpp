#include "drivers/sim/sim_rig_config.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/errors.hpp"

namespace seedumi {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::filesystem::path path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(path_.string() + ": " + what);
  }

  void only(const json& object, const std::string& where,
            std::initializer_list<const char*> keys) const {
    if (!object.is_object()) fail(where + " must be a JSON object");
    const std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& [key, value] : object.items()) {
      if (!allowed.count(key)) fail("unknown key '" + key + "' in " + where);
    }
  }

  double number(const json& object, const char* key, double fallback, double min, double max,
                const std::string& where) const {
    if (!object.contains(key)) return fallback;
    const auto& v = object.at(key);
    if (!v.is_number()) fail(where + "." + key + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < min || x > max) {
      std::ostringstream msg;
      msg << where << "." << key << " = " << x << " is outside [" << min << ", " << max << "]";
      fail(msg.str());
    }
    return x;
  }

  std::uint64_t seed(const json& object, const char* key, std::uint64_t fallback) const {
    if (!object.contains(key)) return fallback;
    const auto& v = object.at(key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
      fail(std::string(key) + " must be a non-negative integer");
    return v.get<std::uint64_t>();
  }

  std::string text(const json& object, const char* key, const std::string& where) const {
    const auto& v = object.at(key);
    if (!v.is_string()) fail(where + "." + key + " must be a string");
    return v.get<std::string>();
  }

  RigActivity activity(const json& item, std::size_t index) const {
    const std::string where = "schedule[" + std::to_string(index) + "]";
    if (!item.is_object()) fail(where + " must be a JSON object");
    if (item.contains("gesture")) {
      only(item, where, {"gesture", "duration_s", "tremor_rad", "timing_jitter"});
      const auto g = gesture_from_name(text(item, "gesture", where));
      if (!g)
        fail(where + ": unknown gesture '" + text(item, "gesture", where) +
             "' (open_close, finger_wave, point, spread)");
      RigActivity a = gesture_activity(*g);
      a.gesture.duration_s = number(item, "duration_s", a.gesture.duration_s, 0.5, 600.0, where);
      a.gesture.tremor_rad = number(item, "tremor_rad", a.gesture.tremor_rad, 0.0, 0.05, where);
      a.gesture.timing_jitter =
          number(item, "timing_jitter", a.gesture.timing_jitter, 0.0, 0.5, where);
      return a;
    }
    only(item, where,
         {"object", "grasp", "squeeze", "approach_s", "close_s", "hold_s", "release_s", "rest_s",
          "tremor_rad", "timing_jitter"});
    if (!item.contains("object")) fail(where + " needs an \"object\" or a \"gesture\"");
    const std::string name = text(item, "object", where);
    const auto object = object_from_name(name);
    if (!object) {
      fail(where + ": unknown object '" + name +
           "' (free_space, rigid_block, marker_pen, rubber_ball, foam_cylinder, sponge_block)");
    }
    RigActivity a = grasp_activity(*object);
    if (item.contains("grasp")) {
      const auto type = grasp_type_from_name(text(item, "grasp", where));
      if (!type) fail(where + ": unknown grasp '" + text(item, "grasp", where) + "'");
      a.grasp.type = *type;
    }
    auto& g = a.grasp;
    g.squeeze = number(item, "squeeze", g.squeeze, 0.0, 3.0, where);
    g.approach_s = number(item, "approach_s", g.approach_s, 0.1, 60.0, where);
    g.close_s = number(item, "close_s", g.close_s, 0.1, 60.0, where);
    g.hold_s = number(item, "hold_s", g.hold_s, 0.1, 600.0, where);
    g.release_s = number(item, "release_s", g.release_s, 0.1, 60.0, where);
    g.rest_s = number(item, "rest_s", g.rest_s, 0.1, 60.0, where);
    g.tremor_rad = number(item, "tremor_rad", g.tremor_rad, 0.0, 0.05, where);
    g.timing_jitter = number(item, "timing_jitter", g.timing_jitter, 0.0, 0.5, where);
    return a;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

RigActivity grasp_activity(SimObject object) {
  RigActivity a;
  a.kind = RigActivity::Kind::Grasp;
  a.object = object;
  a.grasp = default_intent(object);
  return a;
}

RigActivity gesture_activity(Gesture gesture) {
  RigActivity a;
  a.kind = RigActivity::Kind::Gesture;
  a.object = SimObject::FreeSpace;
  a.gesture.gesture = gesture;
  return a;
}

std::vector<RigActivity> default_schedule() {
  std::vector<RigActivity> s{gesture_activity(Gesture::OpenClose)};
  for (SimObject o : kCalibrationObjects) s.push_back(grasp_activity(o));
  s.push_back(gesture_activity(Gesture::FingerWave));
  return s;
}

SimRigConfig parse_sim_rig_config(std::string_view json_text, const std::filesystem::path& path) {
  const Reader r(path);
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    r.fail(std::string("not valid JSON: ") + e.what());
  }
  r.only(root, "the rig config",
         {"rig", "scene", "seed", "human_exo_seed", "robot_exo_seed", "robot_drive",
          "mirror_latency_ms", "pose_rate_hz", "schedule", "t265", "arm", "latency",
          // A task file (resources/sim/tasks/) is also a rig config: its task
          // section is read by drivers/sim/tasks/task_spec.cpp.
          "task"});
  SimRigConfig c;
  if (root.contains("task")) c.task_file = path;
  if (root.contains("rig") && r.text(root, "rig", "config") != "sim") {
    r.fail("rig '" + r.text(root, "rig", "config") + "' is not the simulated rig ('sim')");
  }
  if (root.contains("scene")) {
    std::filesystem::path scene = r.text(root, "scene", "config");
    c.scene = scene.is_absolute() ? scene : path.parent_path() / scene;
  }
  c.seed = r.seed(root, "seed", c.seed);
  c.human_exo_seed = r.seed(root, "human_exo_seed", c.human_exo_seed);
  c.robot_exo_seed = r.seed(root, "robot_exo_seed", c.robot_exo_seed);
  if (root.contains("robot_drive")) {
    const std::string drive = r.text(root, "robot_drive", "config");
    if (drive == "mirror_human")
      c.drive = RobotDrive::MirrorHuman;
    else if (drive == "external")
      c.drive = RobotDrive::External;
    else
      r.fail("robot_drive '" + drive + "' must be 'mirror_human' or 'external'");
  }
  c.mirror_latency_ms =
      r.number(root, "mirror_latency_ms", c.mirror_latency_ms, 0.0, 1000.0, "config");
  c.pose_rate_hz = r.number(root, "pose_rate_hz", c.pose_rate_hz, 1.0, 1000.0, "config");
  if (root.contains("schedule")) {
    const auto& s = root.at("schedule");
    if (!s.is_array() || s.empty()) r.fail("schedule must be a non-empty array");
    for (std::size_t i = 0; i < s.size(); ++i) c.schedule.push_back(r.activity(s[i], i));
  }
  if (root.contains("t265")) {
    const auto& t = root.at("t265");
    r.only(t, "t265",
           {"position_noise_m", "orientation_noise_rad", "drift_walk_m_per_sqrt_s",
            "drift_velocity_m_per_s", "yaw_drift_walk_rad_per_sqrt_s"});
    auto& p = c.t265;
    p.position_noise_sd_m =
        r.number(t, "position_noise_m", p.position_noise_sd_m, 0.0, 0.1, "t265");
    p.orientation_noise_sd_rad =
        r.number(t, "orientation_noise_rad", p.orientation_noise_sd_rad, 0.0, 0.5, "t265");
    p.drift_walk_m_per_sqrt_s =
        r.number(t, "drift_walk_m_per_sqrt_s", p.drift_walk_m_per_sqrt_s, 0.0, 0.1, "t265");
    p.drift_velocity_m_per_s =
        r.number(t, "drift_velocity_m_per_s", p.drift_velocity_m_per_s, 0.0, 0.1, "t265");
    p.yaw_drift_walk_rad_per_sqrt_s = r.number(t, "yaw_drift_walk_rad_per_sqrt_s",
                                               p.yaw_drift_walk_rad_per_sqrt_s, 0.0, 0.5, "t265");
  }
  if (root.contains("arm")) {
    const auto& a = root.at("arm");
    r.only(a, "arm", {"time_constant_s", "delay_s", "max_speed_m_s"});
    c.arm.time_constant_s =
        r.number(a, "time_constant_s", c.arm.time_constant_s, 0.001, 5.0, "arm");
    c.arm.delay_s = r.number(a, "delay_s", c.arm.delay_s, 0.0, 2.0, "arm");
    c.arm.max_speed_m_s = r.number(a, "max_speed_m_s", c.arm.max_speed_m_s, 0.01, 10.0, "arm");
  }
  if (root.contains("latency")) {
    const auto& l = root.at("latency");
    r.only(l, "latency", {"hand_transport_delay_ms", "servo_delay_ms"});
    c.latency.hand_transport_delay_ms = r.number(
        l, "hand_transport_delay_ms", c.latency.hand_transport_delay_ms, 0.0, 1000.0, "latency");
    c.latency.servo_delay_ms =
        r.number(l, "servo_delay_ms", c.latency.servo_delay_ms, 0.0, 1000.0, "latency");
  }
  return c;
}

SimRigConfig load_sim_rig_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open the rig config");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return parse_sim_rig_config(text.str(), path);
}

}  // namespace seedumi
