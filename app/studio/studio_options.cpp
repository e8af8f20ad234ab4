#include "app/studio/studio_options.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/errors.hpp"

namespace seedumi::studio {
namespace {

double parse_seconds(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value) || value < 0.0) {
    throw ConfigError(option + " wants a number of seconds >= 0, not '" + text + "'");
  }
  return value;
}

}  // namespace

double StudioOptions::effective_screenshot_delay_s() const {
  if (screenshot_delay_s) return *screenshot_delay_s;
  if (quit_after_s) return std::max(0.0, *quit_after_s - 0.5);
  return 5.0;
}

std::string studio_usage() {
  return "Usage: seedumi-studio [options]\n"
         "  --rig RIG              sim (default: the MuJoCo rig), synthetic, or a rig file\n"
         "  --data DIR             data root (default: $SEEDUMI_DATA, then "
         "$XDG_DATA_HOME/seedumi)\n"
         "  --task TASK            start on a sim task: spray, ball or wipe (needs the sim rig)\n"
         "  --method METHOD        human (human demo, default) or teleop (teleoperation)\n"
         "  --mapping UID          with --method teleop: the validated mapping to drive the\n"
         "                         robot through (default: the catalog's first)\n"
         "  --operator NAME        operator name to pre-fill\n"
         "  --countdown SECONDS    countdown before an episode starts (default 3, 0 disables)\n"
         "  --screenshot FILE      grab the main window after --screenshot-delay, write PNG\n"
         "  --screenshot-delay S   default: 0.5 s before --quit-after, else 5 s\n"
         "  --screenshot-dir DIR   with --demo-session: one PNG per step of the script\n"
         "  --quit-after SECONDS   quit after this long (the demo session quits when done)\n"
         "  --show-dock NAME       raise this dock (title or object name, e.g. \"3D hands\");\n"
         "                         repeatable, for screenshots of docks that start behind a tab\n"
         "  --split-dock NAME      show this dock beside the one it shares a tab group with\n"
         "                         (e.g. \"3D hands\": the fisheye and the 3D view at once)\n"
         "  --demo-session         scripted short session: two episodes, one labelled success\n"
         "  --reset-layout         ignore the saved window layout\n"
         "Without a display (no DISPLAY, no WAYLAND_DISPLAY, no QT_QPA_PLATFORM) the studio\n"
         "runs offscreen, plays the demo session, writes screenshots and prints where they went.\n";
}

StudioOptions parse_studio_options(const std::vector<std::string>& args) {
  StudioOptions o;
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string arg = args[i];
    std::optional<std::string> inline_value;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw ConfigError(arg + " needs a value");
      return args[++i];
    };
    if (arg == "--rig") {
      const std::string rig = value();
      if (rig != "sim" && rig != "synthetic" && !std::filesystem::is_regular_file(rig)) {
        throw ConfigError("unknown rig '" + rig +
                          "': use sim, synthetic or the path of a rig file");
      }
      o.rig = rig;
    } else if (arg == "--data") {
      o.data_dir = std::filesystem::path(value());
    } else if (arg == "--task") {
      const std::string task = value();
      if (task != "spray" && task != "ball" && task != "wipe")
        throw ConfigError("--task wants spray, ball or wipe, not '" + task + "'");
      o.sim_task = task;
    } else if (arg == "--method") {
      const std::string method = value();
      if (method == "human") {
        o.method = StudioMethod::HumanDemo;
      } else if (method == "teleop") {
        o.method = StudioMethod::Teleoperation;
      } else {
        throw ConfigError("--method wants human or teleop, not '" + method + "'");
      }
    } else if (arg == "--mapping") {
      std::string uid = value();
      if (uid.empty()) throw ConfigError("--mapping wants a mapping uid, not an empty string");
      o.mapping_uid = std::move(uid);
    } else if (arg == "--operator") {
      o.operator_name = value();
    } else if (arg == "--countdown") {
      const double s = parse_seconds(arg, value());
      if (s > 10.0 || s != std::floor(s))
        throw ConfigError("--countdown wants 0..10 whole seconds");
      o.countdown_s = static_cast<int>(s);
    } else if (arg == "--screenshot") {
      o.screenshot_file = std::filesystem::path(value());
    } else if (arg == "--screenshot-delay") {
      o.screenshot_delay_s = parse_seconds(arg, value());
    } else if (arg == "--screenshot-dir") {
      o.screenshot_dir = std::filesystem::path(value());
    } else if (arg == "--quit-after") {
      o.quit_after_s = parse_seconds(arg, value());
    } else if (arg == "--show-dock") {
      std::string name = value();
      if (name.empty()) throw ConfigError("--show-dock wants a dock name, not an empty string");
      o.show_docks.push_back(std::move(name));
    } else if (arg == "--split-dock") {
      std::string name = value();
      if (name.empty()) throw ConfigError("--split-dock wants a dock name, not an empty string");
      o.split_docks.push_back(std::move(name));
    } else if (arg == "--demo-session" && !inline_value) {
      o.demo_session = true;
    } else if (arg == "--reset-layout" && !inline_value) {
      o.reset_layout = true;
    } else if ((arg == "--help" || arg == "-h") && !inline_value) {
      o.show_help = true;
    } else {
      throw ConfigError("unknown option '" + args[i] + "' (see --help)");
    }
  }
  if (o.mapping_uid && o.method != StudioMethod::Teleoperation)
    throw ConfigError("--mapping only applies to --method teleop");
  if ((o.sim_task || o.method == StudioMethod::Teleoperation) && o.rig == "synthetic")
    throw ConfigError(std::string(o.sim_task ? "--task" : "--method teleop") +
                      " needs the sim rig, not --rig synthetic");
  return o;
}

DisplayMode detect_display_mode(const GetEnv& getenv_fn) {
  const auto set = [&](const char* name) {
    const char* v = getenv_fn(name);
    return v != nullptr && *v != '\0';
  };
  if (set("DISPLAY") || set("WAYLAND_DISPLAY") || set("QT_QPA_PLATFORM"))
    return DisplayMode::Screen;
  return DisplayMode::Headless;
}

}  // namespace seedumi::studio
