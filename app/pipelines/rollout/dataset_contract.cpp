#include "app/pipelines/rollout/dataset_contract.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"

namespace seedumi {
namespace {

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw ConfigError(where + ": no \"" + key + "\" (a manifest written by `seedumi export`?)");
  return j.at(key);
}

std::string text(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = field(j, key, where);
  if (!v.is_string()) throw ConfigError(where + ": \"" + key + "\" is not a string");
  return v.get<std::string>();
}

[[noreturn]] void unknown(const std::string& where, const char* key, const std::string& value) {
  throw ConfigError(where + ": \"" + key + "\" is '" + value +
                    "', which this studio does not know");
}

DatasetContract contract_of(const nlohmann::json& m, const std::string& where);

}  // namespace

DatasetContract read_dataset_contract(const std::filesystem::path& dataset) {
  const std::filesystem::path file = dataset / "manifest.json";
  std::ifstream in(file);
  if (!in)
    throw ConfigError(dataset.string() + ": no manifest.json (not a `seedumi export` dataset)");
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file.string() + ": not JSON (" + e.what() + ")");
  }
  const std::string where = file.string();
  try {
    return contract_of(m, where);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong JSON type
    throw ConfigError(where + ": " + e.what());
  }
}

namespace {
DatasetContract contract_of(const nlohmann::json& m, const std::string& where) {
  DatasetContract c;
  c.format = text(m, "format", where);
  c.condition = text(m, "condition", where);
  const nlohmann::json& o = field(m, "options", where);
  const std::string ow = where + " options";
  c.mapping_uid = o.contains("mapping_uid") && o["mapping_uid"].is_string()
                      ? o["mapping_uid"].get<std::string>()
                      : std::string();
  SampleOptions& s = c.sample;
  s.fps = field(o, "fps", ow).get<double>();
  const auto& size = field(o, "image_size", ow);
  if (!size.is_array() || size.size() != 2) throw ConfigError(ow + ": image_size is not [w, h]");
  s.image_width = size[0].get<int>();
  s.image_height = size[1].get<int>();
  const std::string rot = text(o, "wrist_rotation", ow);
  if (rot == "axis_angle")
    s.wrist_rotation = WristRotation::AxisAngle;
  else if (rot == "rot6d")
    s.wrist_rotation = WristRotation::Rot6d;
  else
    unknown(ow, "wrist_rotation", rot);
  const std::string frame = text(o, "wrist_frame", ow);
  if (frame == "absolute")
    s.wrist_frame = WristFrame::Absolute;
  else if (frame == "relative_to_first")
    s.wrist_frame = WristFrame::RelativeToFirst;
  else
    unknown(ow, "wrist_frame", frame);
  s.wrist_in_observation = field(o, "wrist_in_observation", ow).get<bool>()
                               ? WristInObservation::Included
                               : WristInObservation::Excluded;
  const std::string timing = text(o, "action_timing", ow);
  if (timing == "same_tick")
    s.action_timing = ActionTiming::SameTick;
  else if (timing == "next_tick")
    s.action_timing = ActionTiming::NextTick;
  else
    unknown(ow, "action_timing", timing);
  const auto& proj = field(o, "image_projection", ow);
  const std::string kind = text(proj, "kind", ow + " image_projection");
  if (kind == "fisheye") {
    s.projection = ImageProjection::Fisheye;
  } else if (kind == "pinhole") {
    s.projection = ImageProjection::Pinhole;
    s.pinhole_fov_deg = field(proj, "fov_deg", ow).get<double>();
    const auto& l = field(proj, "lens", ow + " image_projection");
    s.lens.width = l.at("width").get<int>();
    s.lens.height = l.at("height").get<int>();
    s.lens.fx = l.at("fx").get<double>();
    s.lens.fy = l.at("fy").get<double>();
    s.lens.cx = l.at("cx").get<double>();
    s.lens.cy = l.at("cy").get<double>();
    s.lens.k = l.at("k").get<decltype(s.lens.k)>();
    s.lens.fov_deg = l.at("fov_deg").get<double>();
  } else {
    unknown(ow, "image_projection.kind", kind);
  }
  validate(s);
  return c;
}
}  // namespace

}  // namespace seedumi
