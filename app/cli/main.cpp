// seedumi: record, recover, list and inspect episodes, calibrate mappings, from scripts and CI.
#include <iostream>

#include "app/cli/cli_context.hpp"
#include "app/cli/cmd_calibrate.hpp"
#include "app/cli/cmd_encoders.hpp"
#include "app/cli/cmd_eval.hpp"
#include "app/cli/cmd_export.hpp"
#include "app/cli/cmd_mapping.hpp"
#include "app/cli/cmd_rig.hpp"
#include "app/cli/cmd_rollout.hpp"
#include "app/cli/cmd_teleop.hpp"
#include "core/errors.hpp"

int main(int argc, char** argv) {
  using namespace seedumi::cli;
  CLI::App app{"SEED-UMI Studio command-line tool"};
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--data", global.data_dir,
                 "data folder (default: $SEEDUMI_DATA, else $XDG_DATA_HOME/seedumi)");
  app.add_flag("--json", global.json, "machine-readable output");
  Runner run;
  add_record_command(app, run);
  add_recover_command(app, run);
  add_list_command(app, run);
  add_inspect_command(app, run);
  add_label_commands(app, run);
  add_collect_command(app, run);
  add_rollout_command(app, run);
  add_eval_command(app, run);
  add_encoders_command(app, run);
  add_rig_command(app, run);
  add_mapping_command(app, run);
  add_calibrate_command(app, run);
  add_export_commands(app, run);
  add_teleop_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run(global);
  } catch (const seedumi::Error& e) {
    std::cerr << "seedumi: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "seedumi: unexpected error: " << e.what() << "\n";
    return 3;
  }
}
