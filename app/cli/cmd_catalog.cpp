// seedumi recover | list | label | note | discard | restore | bin
#include <iostream>

#include "app/cli/cli_context.hpp"
#include "app/cli/json_views.hpp"
#include "core/errors.hpp"

namespace seedumi::cli {
namespace {

int print_recovery(const GlobalOptions& g, const std::vector<RecoveryOutcome>& outcomes) {
  int failures = 0;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : outcomes) {
    out.push_back(to_json(r));
    if (!r.error.empty()) ++failures;
  }
  if (g.json) {
    std::cout << nlohmann::json{{"recovered", out}}.dump(2) << std::endl;
  } else if (outcomes.empty()) {
    std::cout << "nothing to recover\n";
  } else {
    for (const auto& r : outcomes) {
      std::cout << r.uid << "  "
                << (r.error.empty() ? std::string(episode_status_name(r.status))
                                    : "FAILED: " + r.error)
                << "  " << r.folder.string() << "  " << r.note << "\n";
    }
  }
  return failures == 0 ? 0 : 2;
}

struct ListOptions {
  std::string kind, status, task, object, search;
  bool include_discarded = false;
  bool tasks = false;
  bool objects = false;
};

int run_list(const GlobalOptions& g, const ListOptions& o) {
  CliContext ctx(g);
  if (o.tasks || o.objects) {
    nlohmann::json out = nlohmann::json::array();
    if (o.tasks) {
      for (const auto& t : ctx.catalog().tasks())
        out.push_back({{"name", t.name}, {"title", t.title}});
    } else {
      for (const auto& ob : ctx.catalog().objects()) {
        out.push_back({{"name", ob.name},
                       {"title", ob.title},
                       {"stiffness", ob.stiffness},
                       {"grasp_type", ob.grasp_type}});
      }
    }
    std::cout << out.dump(2) << std::endl;
    return 0;
  }
  EpisodeFilter f;
  if (!o.kind.empty()) {
    f.kind = episode_kind_from_name(o.kind);
    if (!f.kind) throw ConfigError("unknown --kind '" + o.kind + "'");
  }
  if (!o.status.empty()) {
    f.status = episode_status_from_name(o.status);
    if (!f.status) throw ConfigError("unknown --status '" + o.status + "'");
  }
  if (!o.task.empty()) f.task = o.task;
  if (!o.object.empty()) f.object = o.object;
  f.text = o.search;
  f.discarded = o.include_discarded ? DiscardedEpisodes::Include : DiscardedEpisodes::Exclude;
  const auto rows = ctx.catalog().list_episodes(f);
  if (g.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rows) out.push_back(to_json(r));
    std::cout << nlohmann::json{{"data", ctx.root().path().string()}, {"episodes", out}}.dump(2)
              << std::endl;
  } else {
    for (const auto& r : rows) {
      std::cout << r.uid << "  " << episode_kind_name(r.kind) << "  "
                << episode_status_name(r.status) << "  " << (r.task.empty() ? "-" : r.task) << "  "
                << format_utc(r.started_ns) << "\n";
    }
    std::cout << rows.size() << " episode(s) in " << ctx.root().path().string() << "\n";
  }
  return 0;
}

}  // namespace

void add_recover_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("recover", "recover episodes left behind by a crash");
  cmd->callback([&run] {
    run = [](const GlobalOptions& g) {
      CliContext ctx(g);  // its start already recovered what it could
      auto outcomes = ctx.recovered_at_start();
      const auto again = ctx.recover_now();  // retries, e.g. after space was freed
      outcomes.insert(outcomes.end(), again.begin(), again.end());
      return print_recovery(g, outcomes);
    };
  });
}

void add_list_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ListOptions>();
  auto* cmd = app.add_subcommand("list", "list episodes in the catalog");
  cmd->add_option("--kind", o->kind, "filter by kind");
  cmd->add_option("--status", o->status, "filter by status (complete, recovered, discarded)");
  cmd->add_option("--task", o->task, "filter by task");
  cmd->add_option("--object", o->object, "filter by object");
  cmd->add_option("--search", o->search, "text in task, object, operator or notes");
  cmd->add_flag("--include-discarded", o->include_discarded, "also list the bin");
  cmd->add_flag("--tasks", o->tasks, "list the known tasks instead");
  cmd->add_flag("--objects", o->objects, "list the known calibration objects instead");
  cmd->callback([o, &run] { run = [o](const GlobalOptions& g) { return run_list(g, *o); }; });
}

void add_label_commands(CLI::App& app, Runner& run) {
  auto uid = std::make_shared<std::string>();
  auto value = std::make_shared<std::string>();

  auto* label = app.add_subcommand("label", "label an episode success or failure");
  label->add_option("episode", *uid, "episode uid")->required();
  label->add_option("label", *value, "success | failure | none")->required();
  label->callback([uid, value, &run] {
    run = [uid, value](const GlobalOptions& g) {
      CliContext ctx(g);
      std::optional<bool> v;
      if (*value == "success")
        v = true;
      else if (*value == "failure")
        v = false;
      else if (*value != "none")
        throw ConfigError("label must be success, failure or none, not '" + *value + "'");
      ctx.catalog().set_success(*uid, v);
      return 0;
    };
  });

  auto* note = app.add_subcommand("note", "set an episode's notes");
  note->add_option("episode", *uid, "episode uid")->required();
  note->add_option("text", *value, "notes")->required();
  note->callback([uid, value, &run] {
    run = [uid, value](const GlobalOptions& g) {
      CliContext ctx(g);
      ctx.catalog().set_notes(*uid, *value);
      return 0;
    };
  });

  auto* discard = app.add_subcommand("discard", "move an episode to the bin (files are kept)");
  discard->add_option("episode", *uid, "episode uid")->required();
  discard->callback([uid, &run] {
    run = [uid](const GlobalOptions& g) {
      CliContext ctx(g);
      ctx.catalog().discard(*uid);
      return 0;
    };
  });

  auto* restore = app.add_subcommand("restore", "take an episode out of the bin");
  restore->add_option("episode", *uid, "episode uid")->required();
  restore->callback([uid, &run] {
    run = [uid](const GlobalOptions& g) {
      CliContext ctx(g);
      ctx.catalog().restore(*uid);
      return 0;
    };
  });

  auto* bin = app.add_subcommand("empty-bin", "delete the files of discarded episodes, for good");
  bin->callback([&run] {
    run = [](const GlobalOptions& g) {
      CliContext ctx(g);
      const auto root = ctx.root().path();
      const auto n = ctx.catalog().empty_bin([&](const EpisodeRecord& r) {
        if (r.relative_path.empty()) return;
        std::error_code ec;
        std::filesystem::remove_all(root / r.relative_path, ec);
        if (ec)
          throw IoError((root / r.relative_path).string() + ": cannot delete: " + ec.message());
      });
      std::cout << (g.json ? nlohmann::json{{"deleted", n}}.dump()
                           : std::to_string(n) + " episode(s) deleted")
                << "\n";
      return 0;
    };
  });
}

}  // namespace seedumi::cli
