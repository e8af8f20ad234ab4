#include "drivers/sim/tasks/task_spec.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "drivers/sim/mujoco_model.hpp"

namespace seedumi {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 3> kKindNames{"spray", "ball", "wipe"};

struct Param {
  const char* name;
  double fallback;
  double min;
  double max;
};

// The operator's variation per demo and the detector's parameters, per kind.
// docs/TASKS.md explains each one.
const std::vector<Param>& operator_table(TaskKind kind) {
  static const std::vector<Param> spray{
      {"squeeze_mean", 1.0, 0.0, 3.0},     {"squeeze_sd", 0.25, 0.0, 1.0},
      {"press_mean", 0.8, 0.0, 3.0},       {"press_sd", 0.35, 0.0, 2.0},
      {"thumb_hold", 1.0, 0.0, 2.0},       {"thumb_open", 1.2, 0.0, 4.0},
      {"approach_sd_m", 0.004, 0.0, 0.05}, {"yaw_sd_rad", 0.05, 0.0, 1.0},
      {"timing_jitter", 0.15, 0.0, 0.5},   {"lift_m", 0.0, 0.0, 0.2}};
  static const std::vector<Param> ball{{"squeeze_mean", 1.0, 0.0, 3.0},
                                       {"squeeze_sd", 0.2, 0.0, 1.0},
                                       {"approach_sd_m", 0.004, 0.0, 0.05},
                                       {"timing_jitter", 0.15, 0.0, 0.5},
                                       {"carry_height_m", 0.19, 0.05, 0.5},
                                       {"release_delay_mean_s", 0.15, -2.0, 2.0},
                                       {"release_delay_sd_s", 0.25, 0.0, 2.0},
                                       {"aim_sd_m", 0.015, 0.0, 0.2},
                                       {"late_finger_delay_mean_s", 0.25, 0.0, 1.0},
                                       {"late_finger_delay_sd_s", 0.08, 0.0, 0.5},
                                       {"lift_s", 1.4, 0.2, 5.0}};
  static const std::vector<Param> wipe{
      {"squeeze_mean", 1.0, 0.0, 3.0},       {"squeeze_sd", 0.2, 0.0, 1.0},
      {"approach_sd_m", 0.004, 0.0, 0.05},   {"timing_jitter", 0.15, 0.0, 0.5},
      {"press_mean_m", 0.006, -0.02, 0.03},  {"press_sd_m", 0.004, 0.0, 0.03},
      {"pitch_mean_m", 0.05, 0.0, 0.2},      {"pitch_sd_m", 0.012, 0.0, 0.1},
      {"sweep_margin_sd_m", 0.01, 0.0, 0.1}, {"sweep_speed_m_s", 0.15, 0.01, 1.0}};
  switch (kind) {
    case TaskKind::Spray:
      return spray;
    case TaskKind::Ball:
      return ball;
    case TaskKind::Wipe:
      break;
  }
  return wipe;
}

const std::vector<Param>& success_table(TaskKind kind) {
  static const std::vector<Param> spray{{"press_depth_m", 0.003, 0.0, 0.006},
                                        {"lift_clear_m", -0.01, -0.1, 0.2},
                                        {"max_tilt_rad", 0.9, 0.0, 1.6},
                                        {"hold_s", 0.03, 0.0, 2.0}};
  static const std::vector<Param> ball{{"basket_half_m", 0.075, 0.01, 0.5},
                                       {"basket_height_m", 0.07, 0.01, 0.5},
                                       {"rest_speed_m_s", 0.05, 0.0, 1.0}};
  static const std::vector<Param> wipe{{"region_half_x_m", 0.09, 0.01, 0.5},
                                       {"region_half_y_m", 0.07, 0.01, 0.5},
                                       {"cell_m", 0.01, 0.001, 0.1},
                                       {"coverage_min", 0.85, 0.0, 1.0},
                                       {"min_force_n", 0.3, 0.0, 100.0}};
  switch (kind) {
    case TaskKind::Spray:
      return spray;
    case TaskKind::Ball:
      return ball;
    case TaskKind::Wipe:
      break;
  }
  return wipe;
}

class Reader {
 public:
  explicit Reader(std::filesystem::path path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(path_.string() + ": " + what);
  }
  void only(const json& o, const std::string& where, const std::set<std::string>& keys) const {
    if (!o.is_object()) fail(where + " must be a JSON object");
    for (const auto& [key, value] : o.items()) {
      if (!keys.count(key)) fail("unknown key '" + key + "' in " + where);
    }
  }
  double number(const json& v, const std::string& where, double min, double max) const {
    if (!v.is_number()) fail(where + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < min || x > max) {
      std::ostringstream msg;
      msg << where << " = " << x << " is outside [" << min << ", " << max << "]";
      fail(msg.str());
    }
    return x;
  }
  std::string text(const json& o, const char* key, const std::string& where) const {
    if (!o.contains(key)) fail(where + " has no '" + key + "'");
    if (!o.at(key).is_string()) fail(where + "." + key + " must be a string");
    return o.at(key).get<std::string>();
  }
  template <std::size_t N>
  std::array<double, N> numbers(const json& v, const std::string& where, double lim) const {
    if (!v.is_array() || v.size() != N)
      fail(where + " must be an array of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
      out[i] = number(v[i], where + "[" + std::to_string(i) + "]", -lim, lim);
    return out;
  }
  std::map<std::string, double> params(const json& root, const char* key,
                                       const std::vector<Param>& table) const {
    std::map<std::string, double> out;
    std::set<std::string> names;
    for (const Param& p : table) {
      out[p.name] = p.fallback;
      names.insert(p.name);
    }
    if (!root.contains(key)) return out;
    const json& o = root.at(key);
    only(o, std::string("task.") + key, names);
    for (const Param& p : table) {
      if (o.contains(p.name))
        out[p.name] = number(o.at(p.name), std::string("task.") + key + "." + p.name, p.min, p.max);
    }
    return out;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

std::string_view task_kind_name(TaskKind kind) {
  return kKindNames.at(static_cast<std::size_t>(kind));
}

std::optional<TaskKind> task_kind_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i) {
    if (kKindNames[i] == name) return static_cast<TaskKind>(i);
  }
  return std::nullopt;
}

TaskSpec parse_task_spec(std::string_view json_text, const std::filesystem::path& path) {
  const Reader r(path);
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    r.fail(std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object() || !root.contains("task")) r.fail("not a task file (no 'task' object)");
  if (!root.contains("scene")) r.fail("a task file names its scene ('scene')");
  TaskSpec spec;
  spec.file = path;
  const std::filesystem::path scene = r.text(root, "scene", "the task file");
  spec.scene = scene.is_absolute() ? scene : path.parent_path() / scene;
  const json& t = root.at("task");
  r.only(t, "task",
         {"name", "kind", "catalog_task", "object", "duration_s", "randomise", "grasp", "operator",
          "success"});
  spec.name = r.text(t, "name", "task");
  const auto kind = task_kind_from_name(r.text(t, "kind", "task"));
  if (!kind) r.fail("task.kind must be spray, ball or wipe");
  spec.kind = *kind;
  spec.catalog_task = r.text(t, "catalog_task", "task");
  if (t.contains("object")) spec.object = r.text(t, "object", "task");
  if (t.contains("duration_s"))
    spec.duration_s = r.number(t.at("duration_s"), "task.duration_s", 1.0, 120.0);
  if (t.contains("randomise")) {
    const json& list = t.at("randomise");
    if (!list.is_array()) r.fail("task.randomise must be an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "task.randomise[" + std::to_string(i) + "]";
      const json& b = list[i];
      r.only(b, where, {"body", "center_m", "half_range_m", "yaw_half_range_rad"});
      BodyRange range;
      range.body = r.text(b, "body", where);
      if (!b.contains("center_m")) r.fail(where + " has no 'center_m'");
      range.center_m = r.numbers<2>(b.at("center_m"), where + ".center_m", 2.0);
      if (b.contains("half_range_m"))
        range.half_range_m = r.numbers<2>(b.at("half_range_m"), where + ".half_range_m", 0.5);
      if (b.contains("yaw_half_range_rad"))
        range.yaw_half_range_rad =
            r.number(b.at("yaw_half_range_rad"), where + ".yaw_half_range_rad", 0.0, 3.2);
      spec.randomise.push_back(range);
    }
  }
  if (!t.contains("grasp")) r.fail("task.grasp is missing");
  const json& g = t.at("grasp");
  r.only(g, "task.grasp",
         {"body", "type", "palm_offset_m", "palm_quat_wxyz", "approach_m", "contact_posture_rad",
          "closure_rad"});
  spec.grasp_body = r.text(g, "body", "task.grasp");
  spec.grasp_type = r.text(g, "type", "task.grasp");
  if (g.contains("palm_offset_m"))
    spec.palm_offset_m = r.numbers<3>(g.at("palm_offset_m"), "task.grasp.palm_offset_m", 0.5);
  if (g.contains("palm_quat_wxyz")) {
    spec.palm_quat_wxyz = r.numbers<4>(g.at("palm_quat_wxyz"), "task.grasp.palm_quat_wxyz", 1.0);
    const auto& q = spec.palm_quat_wxyz;
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n < 0.5) r.fail("task.grasp.palm_quat_wxyz is not a rotation");
    for (double& c : spec.palm_quat_wxyz) c /= n;
  }
  if (g.contains("approach_m"))
    spec.approach_m = r.number(g.at("approach_m"), "task.grasp.approach_m", 0.0, 0.5);
  if (g.contains("contact_posture_rad"))
    spec.contact_posture_rad =
        r.numbers<kJointCount>(g.at("contact_posture_rad"), "task.grasp.contact_posture_rad", 3.2);
  if (g.contains("closure_rad")) {
    if (!spec.contact_posture_rad)
      r.fail("task.grasp.closure_rad needs task.grasp.contact_posture_rad beside it");
    spec.closure_rad = r.numbers<kJointCount>(g.at("closure_rad"), "task.grasp.closure_rad", 3.2);
  }
  spec.operator_params = r.params(t, "operator", operator_table(spec.kind));
  spec.success_params = r.params(t, "success", success_table(spec.kind));
  return spec;
}

TaskSpec load_task_spec(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path.string() + ": cannot read the task file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_task_spec(text.str(), path);
}

std::filesystem::path default_task_file(std::string_view name) {
  return default_resources_dir() / "sim" / "tasks" / (std::string(name) + ".json");
}

}  // namespace seedumi
