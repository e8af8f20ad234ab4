// seedumi-calibrate: `seedumi calibrate` on its own (the mapping calibration
// pipeline: babbling, f_θ0, paired replay, forward model, Eq. 1, evaluation).
#include <iostream>

#include "app/cli/cmd_calibrate.hpp"
#include "core/errors.hpp"

int main(int argc, char** argv) {
  using namespace seedumi::cli;
  CLI::App app{"SEED-UMI Studio mapping calibration"};
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--data", global.data_dir, "data folder (default: $SEEDUMI_DATA, else XDG)");
  app.add_flag("--json", global.json, "machine-readable output");
  Runner run;
  add_calibrate_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run(global);
  } catch (const seedumi::Error& e) {
    std::cerr << "seedumi-calibrate: error: " << e.what() << "\n";
    return 2;
  }
}
