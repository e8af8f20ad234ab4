#include "core/eval/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.hpp"

namespace seedumi {
namespace {

using nlohmann::json;

// Where a value sits, for messages: "campaign.json: cells[2].policy".
struct Where {
  std::string source;
  std::string path;
  Where at(const std::string& key) const { return {source, path.empty() ? key : path + "." + key}; }
  Where index(std::size_t i) const { return {source, path + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(source + ": " + (path.empty() ? "" : path + ": ") + what);
  }
};

void check_keys(const json& j, const Where& w, std::initializer_list<const char*> known) {
  if (!j.is_object()) w.fail("expected a JSON object");
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      w.fail("unknown field \"" + key + "\" (known: " + list + ")");
    }
  }
}

std::string text(const json& j, const char* key, const Where& w, bool required = true) {
  if (!j.contains(key)) {
    if (required) w.fail(std::string("missing \"") + key + "\"");
    return {};
  }
  if (!j.at(key).is_string()) w.at(key).fail("expected a string");
  return j.at(key).get<std::string>();
}

template <typename T>
T number(const json& j, const char* key, const Where& w, T fallback) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) w.at(key).fail("expected a number");
  } else {
    if (!v.is_number_integer()) w.at(key).fail("expected an integer");
  }
  return v.get<T>();
}

void check_name(const std::string& name, const Where& w) {
  const bool ok =
      !name.empty() && name.size() <= 64 && name[0] != '.' &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      });
  if (!ok) w.fail("'" + name + "' is not a name (1..64 of A-Z a-z 0-9 . _ -, not starting with .)");
}

std::vector<std::string> names(const json& j, const char* key, const Where& w) {
  if (!j.contains(key)) w.fail(std::string("missing \"") + key + "\"");
  const json& a = j.at(key);
  const Where wa = w.at(key);
  if (!a.is_array() || a.empty()) wa.fail("expected a non-empty array of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) wa.index(i).fail("expected a string");
    const std::string n = a[i].get<std::string>();
    check_name(n, wa.index(i));
    if (std::find(out.begin(), out.end(), n) != out.end()) wa.fail("'" + n + "' is listed twice");
    out.push_back(n);
  }
  return out;
}

ExportCondition condition_named(const std::string& name, const Where& w) {
  const auto c = export_condition_from_name(name);
  if (!c) w.fail("condition '" + name + "' is not T, P- or P+");
  return *c;
}

std::vector<CampaignCondition> parse_conditions(const json& j, const Where& w) {
  if (!j.contains("conditions")) w.fail("missing \"conditions\"");
  const json& a = j.at("conditions");
  const Where wa = w.at("conditions");
  if (!a.is_array() || a.empty()) wa.fail("expected a non-empty array");
  std::vector<CampaignCondition> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Where wi = wa.index(i);
    check_keys(a[i], wi, {"condition", "mapping"});
    CampaignCondition c;
    c.condition = condition_named(text(a[i], "condition", wi), wi.at("condition"));
    c.mapping_uid = text(a[i], "mapping", wi, false);
    const bool needs_mapping = c.condition != ExportCondition::T;
    if (needs_mapping && c.mapping_uid.empty())
      wi.fail(std::string(export_condition_name(c.condition)) +
              " needs \"mapping\": the mapping its training data went through");
    if (!needs_mapping && !c.mapping_uid.empty())
      wi.fail("T (teleoperation data) goes through no mapping; drop \"mapping\"");
    for (const auto& seen : out)
      if (seen.condition == c.condition)
        wi.fail(std::string(export_condition_name(c.condition)) + " is listed twice");
    out.push_back(c);
  }
  return out;
}

CampaignExecution parse_execution(const json& j, const Where& w) {
  CampaignExecution e;
  if (!j.contains("execution")) return e;
  const Where we = w.at("execution");
  check_keys(j.at("execution"), we, {"mode", "execute_steps", "decay", "horizon"});
  const json& x = j.at("execution");
  if (x.contains("mode")) e.mode = text(x, "mode", we);
  if (e.mode != "receding" && e.mode != "ensemble")
    we.at("mode").fail("'" + e.mode + "': receding or ensemble");
  const auto steps = number<std::int64_t>(x, "execute_steps", we, 8);
  const auto horizon = number<std::int64_t>(x, "horizon", we, 16);
  e.decay = number<double>(x, "decay", we, 0.01);
  if (steps < 1) we.at("execute_steps").fail("must be >= 1");
  if (horizon < 1) we.at("horizon").fail("must be >= 1");
  if (!(e.decay >= 0.0) || !std::isfinite(e.decay)) we.at("decay").fail("must be >= 0");
  e.execute_steps = static_cast<std::size_t>(steps);
  e.horizon = static_cast<std::size_t>(horizon);
  return e;
}

std::string absolute_under(const std::string& path, const std::filesystem::path& base_dir) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  if (p.is_relative()) p = base_dir / p;
  return p.lexically_normal().string();
}

CampaignCell parse_cell(const json& c, const Where& w, const Campaign& campaign,
                        const std::filesystem::path& base_dir) {
  check_keys(c, w, {"task", "backbone", "condition", "policy", "dataset", "prompt"});
  CampaignCell cell;
  cell.task = text(c, "task", w);
  cell.backbone = text(c, "backbone", w);
  cell.condition = condition_named(text(c, "condition", w), w.at("condition"));
  const auto& t = campaign.tasks;
  const auto& b = campaign.backbones;
  if (std::find(t.begin(), t.end(), cell.task) == t.end())
    w.at("task").fail("'" + cell.task + "' is not one of the campaign's tasks");
  if (std::find(b.begin(), b.end(), cell.backbone) == b.end())
    w.at("backbone").fail("'" + cell.backbone + "' is not one of the campaign's backbones");
  const auto& cs = campaign.conditions;
  if (std::none_of(cs.begin(), cs.end(),
                   [&](const CampaignCondition& x) { return x.condition == cell.condition; }))
    w.at("condition").fail("is not one of the campaign's conditions");
  const Where wc{w.source, w.path + " (" + cell_label(cell) + ")"};
  cell.policy = text(c, "policy", wc);
  if (cell.policy.empty()) wc.at("policy").fail("is empty");
  const bool is_file = cell.policy.rfind("ws://", 0) != 0 && cell.policy.rfind("replay:", 0) != 0;
  if (is_file) {
    if (cell.policy.size() < 4 || cell.policy.substr(cell.policy.size() - 3) != ".pt")
      wc.at("policy").fail("'" + cell.policy + "': expected ws://HOST:PORT, FILE.pt or replay:UID");
    cell.policy = absolute_under(cell.policy, base_dir);
  }
  cell.dataset = absolute_under(text(c, "dataset", wc, false), base_dir);
  if (is_file && cell.dataset.empty())
    wc.fail("a TorchScript policy needs \"dataset\" (its meta/stats.json normalises it)");
  cell.prompt = text(c, "prompt", wc, false);
  return cell;
}

// Every task x backbone x condition exactly once, reordered into that nesting.
std::vector<CampaignCell> parse_cells(const json& j, const Where& w, const Campaign& campaign,
                                      const std::filesystem::path& base_dir) {
  if (!j.contains("cells")) w.fail("missing \"cells\"");
  const json& a = j.at("cells");
  const Where wa = w.at("cells");
  if (!a.is_array()) wa.fail("expected an array");
  std::vector<CampaignCell> given;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CampaignCell cell = parse_cell(a[i], wa.index(i), campaign, base_dir);
    for (const auto& g : given)
      if (g.task == cell.task && g.backbone == cell.backbone && g.condition == cell.condition)
        wa.index(i).fail("cell " + cell_label(cell) + " is given twice");
    given.push_back(std::move(cell));
  }
  std::vector<CampaignCell> ordered;
  for (const auto& task : campaign.tasks)
    for (const auto& backbone : campaign.backbones)
      for (const auto& c : campaign.conditions) {
        const auto it = std::find_if(given.begin(), given.end(), [&](const CampaignCell& g) {
          return g.task == task && g.backbone == backbone && g.condition == c.condition;
        });
        if (it == given.end())
          wa.fail("no cell for " + task + " / " + backbone + " / " +
                  std::string(export_condition_name(c.condition)) +
                  " (every task x backbone x condition needs its policy)");
        ordered.push_back(*it);
      }
  return ordered;
}

}  // namespace

std::string cell_label(const CampaignCell& cell) {
  return cell.task + " / " + cell.backbone + " / " +
         std::string(export_condition_name(cell.condition));
}

const CampaignCell& Campaign::cell(std::string_view task, std::string_view backbone,
                                   ExportCondition condition) const {
  for (const auto& c : cells)
    if (c.task == task && c.backbone == backbone && c.condition == condition) return c;
  throw ConfigError("campaign " + name + " has no cell " + std::string(task) + " / " +
                    std::string(backbone) + " / " + std::string(export_condition_name(condition)));
}

const CampaignCondition& Campaign::condition_of(ExportCondition condition) const {
  for (const auto& c : conditions)
    if (c.condition == condition) return c;
  throw ConfigError("campaign " + name + " has no condition " +
                    std::string(export_condition_name(condition)));
}

Campaign parse_campaign(std::string_view json_text, const std::string& source,
                        const std::filesystem::path& base_dir) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception& e) {
    throw ConfigError(source + ": not JSON (" + e.what() + ")");
  }
  const Where w{source, ""};
  check_keys(j, w,
             {"name", "tasks", "backbones", "conditions", "rollouts_per_cell", "seed", "duration_s",
              "execution", "cells"});
  Campaign c;
  c.name = text(j, "name", w);
  check_name(c.name, w.at("name"));
  c.tasks = names(j, "tasks", w);
  c.backbones = names(j, "backbones", w);
  c.conditions = parse_conditions(j, w);
  const auto rollouts = number<std::int64_t>(j, "rollouts_per_cell", w, 20);
  if (rollouts < 1 || rollouts > 10'000) w.at("rollouts_per_cell").fail("must be 1..10000");
  c.rollouts_per_cell = static_cast<int>(rollouts);
  const auto seed = number<std::int64_t>(j, "seed", w, 1);
  if (seed < 0) w.at("seed").fail("must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  c.duration_s = number<double>(j, "duration_s", w, 10.0);
  if (!(c.duration_s > 0.0) || !std::isfinite(c.duration_s))
    w.at("duration_s").fail("must be > 0 seconds");
  c.execution = parse_execution(j, w);
  c.cells = parse_cells(j, w, c, base_dir);
  return c;
}

std::string campaign_to_json(const Campaign& c) {
  json conditions = json::array();
  for (const auto& x : c.conditions) {
    json o{{"condition", std::string(export_condition_name(x.condition))}};
    if (!x.mapping_uid.empty()) o["mapping"] = x.mapping_uid;
    conditions.push_back(o);
  }
  json cells = json::array();
  for (const auto& x : c.cells) {
    json o{{"task", x.task},
           {"backbone", x.backbone},
           {"condition", std::string(export_condition_name(x.condition))},
           {"policy", x.policy}};
    if (!x.dataset.empty()) o["dataset"] = x.dataset;
    if (!x.prompt.empty()) o["prompt"] = x.prompt;
    cells.push_back(o);
  }
  return json{{"name", c.name},
              {"tasks", c.tasks},
              {"backbones", c.backbones},
              {"conditions", conditions},
              {"rollouts_per_cell", c.rollouts_per_cell},
              {"seed", c.seed},
              {"duration_s", c.duration_s},
              {"execution",
               {{"mode", c.execution.mode},
                {"execute_steps", c.execution.execute_steps},
                {"decay", c.execution.decay},
                {"horizon", c.execution.horizon}}},
              {"cells", cells}}
      .dump(2);
}

}  // namespace seedumi
