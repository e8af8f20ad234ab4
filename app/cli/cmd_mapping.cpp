// seedumi mapping list [--rig R] | show UID | activate UID | retire UID
// The fitted mappings of each rig as the catalog records them (docs/CATALOG.md).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <utility>

#include "app/cli/cli_context.hpp"
#include "app/cli/cmd_mapping.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

nlohmann::json to_json(const MappingRecord& m, const DataRoot& root) {
  nlohmann::json metrics = nlohmann::json::parse(m.metrics_json, nullptr, false);
  if (metrics.is_discarded()) metrics = m.metrics_json;
  nlohmann::json j{{"uid", m.uid},
                   {"rig", m.rig},
                   {"kind", m.kind},
                   {"status", mapping_status_name(m.status)},
                   {"validation", m.validation == MappingValidation::Passed ? "passed" : "failed"},
                   {"folder", (root.path() / m.relative_path).string()},
                   {"created_ns", m.created_ns},
                   {"metrics", metrics},
                   {"notes", m.notes}};
  if (!m.parent_uid.empty()) j["parent_uid"] = m.parent_uid;
  if (m.activated_ns) j["activated_ns"] = *m.activated_ns;
  return j;
}

// P+'s held-out free / contact RMSE as "%.5f" text, "-" where the row has none (a p_minus from
// `calibrate fit`, a p_plus from `calibrate finetune` before any `calibrate all` scored it).
std::pair<std::string, std::string> p_plus_columns(const MappingRecord& m) {
  const auto row = nlohmann::json::parse(m.metrics_json, nullptr, false);
  // Rows store the report's shape ({"mappings": {...}}); rows written before kept the map alone.
  const auto j = row.is_object() && row.contains("mappings") ? row["mappings"] : row;
  auto text = [&](const char* field) -> std::string {
    if (j.is_discarded() || !j.is_object() || !j.contains("p_plus") || !j["p_plus"].is_object() ||
        !j["p_plus"].contains(field) || !j["p_plus"][field].is_number())
      return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.5f", j["p_plus"][field].get<double>());
    return buf;
  };
  return {text("free_rmse_rad"), text("contact_rmse_rad")};
}

struct MappingOptions {
  std::string rig;
  std::string uid;
};

}  // namespace

void add_mapping_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<MappingOptions>();
  auto* cmd = app.add_subcommand("mapping", "fitted encoder-to-command mappings per rig");
  cmd->require_subcommand(1);
  auto* list = cmd->add_subcommand("list", "every mapping, newest first; * marks the active one");
  list->add_option("--rig", opts->rig, "only this rig's");
  list->callback([opts, &run] {
    run = [opts](const GlobalOptions& g) {
      CliContext ctx(g);
      const auto all = ctx.catalog().mappings(opts->rig);
      if (g.json) {
        nlohmann::json out = nlohmann::json::array();
        for (const auto& m : all) out.push_back(to_json(m, ctx.root()));
        std::cout << out.dump(2) << std::endl;
        return 0;
      }
      std::printf("  %-38s %-10s %-8s %-9s %-10s %12s %12s\n", "uid", "rig", "kind", "status",
                  "validation", "P+ free rad", "P+ contact");
      for (const auto& m : all) {
        const auto [free_rad, contact_rad] = p_plus_columns(m);
        std::printf("%s %-38s %-10s %-8s %-9s %-10s %12s %12s\n",
                    m.status == MappingStatus::Active ? "*" : " ", m.uid.c_str(), m.rig.c_str(),
                    m.kind.c_str(), std::string(mapping_status_name(m.status)).c_str(),
                    m.validation == MappingValidation::Passed ? "passed" : "failed",
                    free_rad.c_str(), contact_rad.c_str());
      }
      return 0;
    };
  });
  auto* show = cmd->add_subcommand("show", "one mapping's record and metrics as JSON");
  show->add_option("uid", opts->uid, "mapping uid")->required();
  show->callback([opts, &run] {
    run = [opts](const GlobalOptions& g) {
      CliContext ctx(g);
      const auto m = ctx.catalog().get_mapping(opts->uid);
      if (!m)
        throw ConfigError("no mapping '" + opts->uid + "'; `seedumi mapping list` shows them");
      std::cout << to_json(*m, ctx.root()).dump(2) << std::endl;
      return 0;
    };
  });
  auto* activate = cmd->add_subcommand("activate", "make a mapping its rig's active one");
  activate->add_option("uid", opts->uid, "mapping uid")->required();
  activate->callback([opts, &run] {
    run = [opts](const GlobalOptions& g) {
      CliContext ctx(g);
      ctx.catalog().activate_mapping(opts->uid);
      std::cout << opts->uid << " is active for rig '" << ctx.catalog().get_mapping(opts->uid)->rig
                << "'\n";
      return 0;
    };
  });
  auto* retire = cmd->add_subcommand("retire", "stop using the active mapping of its rig");
  retire->add_option("uid", opts->uid, "mapping uid")->required();
  retire->callback([opts, &run] {
    run = [opts](const GlobalOptions& g) {
      CliContext ctx(g);
      ctx.catalog().retire_mapping(opts->uid);
      return 0;
    };
  });
}

}  // namespace seedumi::cli
