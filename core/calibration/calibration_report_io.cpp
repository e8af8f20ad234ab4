#include "core/calibration/calibration_report_io.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace seedumi {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(source_ + ": report field '" + path + "' " + what);
  }

  const nlohmann::json& need(const nlohmann::json& j, const std::string& key,
                             const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path + key, "is missing");
    return j.at(key);
  }

  double number(const nlohmann::json& j, const std::string& key, const std::string& path) const {
    const nlohmann::json& v = need(j, key, path);
    if (!v.is_number()) fail(path + key, "is not a number");
    return v.get<double>();
  }

  // Optional figures (older reports lack hold / moving / excess): 0 when absent.
  double number_or_zero(const nlohmann::json& j, const std::string& key,
                        const std::string& path) const {
    return j.is_object() && j.contains(key) ? number(j, key, path) : 0.0;
  }

  std::size_t count(const nlohmann::json& j, const std::string& key,
                    const std::string& path) const {
    const nlohmann::json& v = need(j, key, path);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      fail(path + key, "is not a count");
    return v.get<std::size_t>();
  }

  JointVector joints_or_zero(const nlohmann::json& j, const std::string& key,
                             const std::string& path) const {
    JointVector out{};
    if (!j.is_object() || !j.contains(key)) return out;
    const nlohmann::json& v = j.at(key);
    if (!v.is_array() || v.size() != kJointCount)
      fail(path + key, "is not a list of " + std::to_string(kJointCount) + " numbers");
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (!v[i].is_number()) fail(path + key, "holds a value that is not a number");
      out[i] = v[i].get<double>();
    }
    return out;
  }

  template <typename T>
  std::vector<T> list_or_empty(const nlohmann::json& j, const std::string& key,
                               const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) return {};
    try {
      return j.at(key).get<std::vector<T>>();
    } catch (const nlohmann::json::exception&) {
      fail(path + key, "is not a list of the expected type");
    }
  }

  TrackingErrorStats stats(const nlohmann::json& j, const std::string& prefix, std::size_t samples,
                           const std::string& path) const {
    TrackingErrorStats s;
    s.overall_rmse_rad = number_or_zero(j, prefix + "_rmse_rad", path);
    s.overall_max_abs_rad = number_or_zero(j, prefix + "_max_abs_rad", path);
    s.overall_samples = samples;
    s.rmse_rad = joints_or_zero(j, "joint_" + prefix + "_rmse_rad", path);
    s.samples.fill(samples);
    return s;
  }

  TrackingMetrics metrics(const nlohmann::json& j, const std::string& path) const {
    TrackingMetrics m;
    const std::size_t free = count(j, "free_samples", path);
    const std::size_t contact = count(j, "contact_samples", path);
    m.free_space = stats(j, "free", free, path);
    m.contact = stats(j, "contact", contact, path);
    m.all = stats(j, "all", free + contact, path);
    m.all.overall_rmse_rad = number(j, "all_rmse_rad", path);
    const std::size_t hold = j.contains("hold_samples") ? count(j, "hold_samples", path) : 0;
    const std::size_t moving = j.contains("moving_samples") ? count(j, "moving_samples", path) : 0;
    m.hold = stats(j, "hold", hold, path);
    m.moving = stats(j, "moving", moving, path);
    m.contact_excess.overall_rad = number_or_zero(j, "contact_excess_rad", path);
    m.contact_excess.rad = joints_or_zero(j, "joint_contact_excess_rad", path);
    m.lag.lag_s = joints_or_zero(j, "joint_lag_s", path);
    return m;
  }

 private:
  std::string source_;
};

}  // namespace

CalibrationReport report_from_json(const nlohmann::json& j, const std::string& source) {
  const Reader in(source);
  if (!j.is_object()) in.fail("", "(the whole report) is not a JSON object");
  CalibrationReport r;
  r.cancelled = j.value("cancelled", false);
  r.wall_s = in.number_or_zero(j, "wall_s", "");
  r.babbling_samples = j.contains("babbling_samples") ? in.count(j, "babbling_samples", "") : 0;
  r.paired_rows = j.contains("paired_rows") ? in.count(j, "paired_rows", "") : 0;
  r.train_seeds = in.list_or_empty<std::uint64_t>(j, "train_seeds", "");
  r.heldout_seeds = in.list_or_empty<std::uint64_t>(j, "heldout_seeds", "");
  r.objects = in.list_or_empty<std::string>(j, "objects", "");
  r.f0_val_loss = in.number_or_zero(j, "f0_val_loss", "");
  r.f0_loss = in.list_or_empty<double>(j, "f0_loss", "");
  r.g_val_loss = in.number_or_zero(j, "g_val_loss", "");
  r.options.unseen_objects = in.list_or_empty<std::string>(j, "unseen_objects", "");
  if (j.contains("options") && j["options"].is_object()) {
    const nlohmann::json& o = j["options"];
    if (o.contains("seed")) r.options.seed = in.count(o, "seed", "options.");
    if (o.contains("refine_rounds"))
      r.options.refine_rounds = in.count(o, "refine_rounds", "options.");
    if (o.contains("history_length_k"))
      r.options.history_length = in.count(o, "history_length_k", "options.");
    if (o.contains("history_memory")) {  // absent before the memory existed: off
      const auto m = history_memory_from_name(o.value("history_memory", std::string()));
      if (!m) in.fail("options.history_memory", "is neither 'off' nor 'contact-onset'");
      r.options.history_memory = *m;
    }
  }
  const nlohmann::json& maps = in.need(j, "mappings", "");
  if (!maps.is_object()) in.fail("mappings", "is not an object");
  // p_minus, p_plus, polynomial first (the order the wizard scores them), then the baselines.
  std::vector<std::string> names;
  for (const char* first : {"p_minus", "p_plus", "polynomial"})
    if (maps.contains(first)) names.emplace_back(first);
  for (const auto& [name, value] : maps.items())
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  for (const std::string& name : names) {
    const std::string path = "mappings." + name + ".";
    MappingEvaluation e;
    e.name = name;
    e.overall = in.metrics(maps.at(name), path);
    if (maps.at(name).contains("per_object")) {
      for (const auto& [object, value] : maps.at(name).at("per_object").items())
        e.per_object[object] = in.metrics(value, path + "per_object." + object + ".");
    }
    r.mappings.push_back(std::move(e));
  }
  if (j.contains("scoring") && j["scoring"].is_object())
    r.contact_source = j["scoring"].value("contact_source", std::string());
  if (j.contains("rounds") && j["rounds"].is_array()) {
    for (const nlohmann::json& rr : j["rounds"]) {
      RoundReport round;
      round.round = rr.value("round", std::size_t(0));
      round.g_val_loss = rr.value("g_val_loss", 0.0);
      round.finetune_loss = in.list_or_empty<double>(rr, "finetune_loss", "rounds[].");
      round.g_loss = in.list_or_empty<double>(rr, "g_loss", "rounds[].");
      r.rounds.push_back(std::move(round));
    }
  }
  return r;
}

}  // namespace seedumi
