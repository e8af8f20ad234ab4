#pragma once
// Command-line options of seedumi-studio, parsed without a QApplication (the
// headless decision has to be made before one exists).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace seedumi::studio {

// Screen: a display exists or the user picked a Qt platform; Headless: neither.
enum class DisplayMode : std::uint8_t { Screen = 0, Headless };

// --method: how the session's demonstrations are made (paper: H and T).
enum class StudioMethod : std::uint8_t { HumanDemo = 0, Teleoperation };

struct StudioOptions {
  std::string rig = "sim";  // sim | synthetic | a rig file (resources/rigs/*.json)
  std::optional<std::filesystem::path> data_dir;  // --data; empty: SEEDUMI_DATA, then XDG
  std::optional<std::filesystem::path> screenshot_file;
  std::optional<double> screenshot_delay_s;  // default: just before --quit-after, else 5 s
  std::optional<std::filesystem::path> screenshot_dir;  // milestone shots of --demo-session
  std::optional<double> quit_after_s;
  // --show-dock, repeatable: docks (object name or title) raised before screenshots, in order.
  std::vector<std::string> show_docks;
  // --split-dock, repeatable: docks taken out of their tab group, shown beside their neighbour.
  std::vector<std::string> split_docks;
  // The setup the session starts in, as if picked in the Session panel: --task spray|ball|wipe,
  // --method human|teleop, --mapping UID (teleop only; default: the catalog's first validated
  // mapping). Unset: what the rig runs (a task rig file runs its task).
  std::optional<std::string> sim_task;
  std::optional<StudioMethod> method;
  std::optional<std::string> mapping_uid;
  bool demo_session = false;
  bool reset_layout = false;
  int countdown_s = 3;
  std::string operator_name;
  bool show_help = false;

  // When the single screenshot is taken, from the start of the event loop.
  double effective_screenshot_delay_s() const;
};

// Throws ConfigError naming the offending option. argv[0] is skipped.
StudioOptions parse_studio_options(const std::vector<std::string>& args);
std::string studio_usage();

// Headless when nothing can show a window: no DISPLAY, no WAYLAND_DISPLAY and no
// QT_QPA_PLATFORM chosen by the user. `getenv` is injected for tests.
using GetEnv = std::function<const char*(const char*)>;
DisplayMode detect_display_mode(const GetEnv& getenv_fn);

}  // namespace seedumi::studio
