// Frame rate of the 3D hands view as the user sees it: both hands animating
// (every joint on its own sine, human and robot out of phase), the panel alone
// in a top-level window of --width x --height, --frames frames each refreshed,
// rendered and presented (the GL window's swap; frameSwapped is counted and
// must match) before the next. Prints JSON. Run under Xvfb for llvmpipe:
//   xvfb-run -a -s "-screen 0 1280x800x24" build/bench/bench_exo_view [--frames 300]
//       [--width 1280] [--height 800] [--software] [--no-hands] [--png FILE]
// --no-hands measures what a frame costs without geometry (clear, overlay, present).
// Named exo_view_bench.cpp so the bench/ glob (bench_*.cpp, core only) skips it.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include <QApplication>
#include <QWindow>

#include "core/errors.hpp"
#include "widgets/exo/exo_gl_window.hpp"
#include "widgets/exo/exo_panel.hpp"

using namespace seedumi;

namespace {

class AnimatedPoses final : public HandPoseSource {
 public:
  double t_s = 0.0;
  bool draw_hands = true;  // false: the frame's fixed cost (clear, compose, present) alone
  HandPoses poses() const override {
    HandPoses p;
    if (!draw_hands) return p;
    JointVector human{};
    JointVector robot{};
    const HandLayout& layout = HandLayout::wuji();
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const JointLimits& lim = layout.joint(i).limits;
      const double mid = 0.5 * (lim.lower_rad + lim.upper_rad);
      const double amp = 0.35 * lim.span_rad();
      const double w = 1.5 + 0.1 * static_cast<double>(i);
      human[i] = mid + amp * std::sin(w * t_s);
      robot[i] = mid + amp * std::sin(w * t_s - 0.4);  // the robot lags the operator
    }
    p.human_rad = human;
    p.robot_rad = robot;
    return p;
  }
};

struct Args {
  int frames = 300;
  int width = 1280;
  int height = 800;
  bool software = false;
  bool no_hands = false;
  std::string png;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ConfigError("option " + k + " needs a value");
      return argv[++i];
    };
    if (k == "--frames") {
      a.frames = std::stoi(value());
    } else if (k == "--width") {
      a.width = std::stoi(value());
    } else if (k == "--height") {
      a.height = std::stoi(value());
    } else if (k == "--software") {
      a.software = true;
    } else if (k == "--no-hands") {
      a.no_hands = true;
    } else if (k == "--png") {
      a.png = value();
    } else {
      throw ConfigError("unknown option " + k);
    }
  }
  if (a.frames < 1 || a.width < 64 || a.height < 64) {
    throw ConfigError("--frames must be >= 1 and the window at least 64x64");
  }
  return a;
}

// User + system time of this process, llvmpipe's rasterizer threads included:
// unlike wall time it barely moves when other processes share the cores.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_exo_view: error: " << e.what() << "\n";
    return 2;
  }
  QApplication app(argc, argv);
  std::shared_ptr<const ExoModels> models;
  try {
    const char* res = std::getenv("SEEDUMI_RESOURCES");
    models =
        ExoModels::load(std::filesystem::path(res && *res ? res : SEEDUMI_RESOURCES_DIR) / "hand");
  } catch (const Error& e) {
    std::cerr << "bench_exo_view: error: " << e.what() << "\n";
    return 1;
  }
  const OpenGlProbe probe = probe_opengl();
  AnimatedPoses source;
  source.draw_hands = !args.no_hands;
  ExoPanel panel(models, &source,
                 args.software ? ExoRenderRequest::Software : ExoRenderRequest::Auto);
  panel.resize(args.width, args.height);
  panel.show();
  for (int i = 0; i < 200 && !(panel.windowHandle() && panel.windowHandle()->isExposed()); ++i) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  ExoGlWindow* gl = panel.glWindow();
  int frames_swapped = 0;
  if (gl != nullptr) {
    QObject::connect(gl, &QOpenGLWindow::frameSwapped, [&frames_swapped] { ++frames_swapped; });
  }
  auto one_frame = [&] {
    panel.refresh();  // new poses; the view schedules a frame (update())
    if (gl != nullptr) {
      // As in the studio: Qt delivers the update request (QT_QPA_UPDATE_IDLE_TIME,
      // 5 ms by default), paintGL runs and the window swaps. Wait for that swap.
      const int target = frames_swapped + 1;
      while (frames_swapped < target)
        QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents);
    } else {
      panel.view()->repaint();
    }
    QCoreApplication::processEvents();
  };
  constexpr double kFrameStepS = 1.0 / 60.0;
  for (int i = 0; i < 20; ++i) {  // warm-up: shader compile, first uploads
    source.t_s += kFrameStepS;
    one_frame();
  }
  const int swapped_before = frames_swapped;
  std::vector<double> ms;
  ms.reserve(static_cast<std::size_t>(args.frames));
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start_s = process_cpu_s();
  for (int i = 0; i < args.frames; ++i) {
    source.t_s += kFrameStepS;
    const auto t0 = std::chrono::steady_clock::now();
    one_frame();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_s = process_cpu_s() - cpu_start_s;
  const int presented = frames_swapped - swapped_before;
  if (!args.png.empty()) panel.grabView().save(QString::fromStdString(args.png), "PNG");

  std::size_t triangles = 0;
  for (const auto* m : {&models->hand, &models->exo}) {
    for (const auto& l : m->links()) triangles += 2 * l.mesh.triangle_count();  // two hands
  }
  nlohmann::json out;
  out["bench"] = "exo_view";
  out["path"] = panel.renderPath() == ExoRenderPath::OpenGL ? "opengl" : "software";
  out["renderer"] = probe.detail.toStdString();
  out["platform"] = QGuiApplication::platformName().toStdString();
  out["width"] = args.width;
  out["height"] = args.height;
  out["frames"] = args.frames;
  out["hands"] = args.no_hands ? 0 : 2;
  out["fps"] = static_cast<double>(args.frames) / total_s;
  out["ms_per_frame"] = {
      {"mean", std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size())},
      {"p50", percentile(ms, 0.5)},
      {"p95", percentile(ms, 0.95)},
      {"max", *std::max_element(ms.begin(), ms.end())}};
  out["cpu_ms_per_frame"] = 1000.0 * cpu_s / static_cast<double>(args.frames);
  out["load_average_1min"] = [] {
    double load[1] = {0.0};
    return getloadavg(load, 1) == 1 ? load[0] : -1.0;
  }();
  out["triangles_per_frame"] = triangles;
  if (gl != nullptr) {
    out["draw_calls_per_frame"] = gl->lastDrawCalls();
    out["frames_presented"] = presented;
  }
  std::cout << out.dump(2) << std::endl;
  if (gl != nullptr && presented != args.frames) {
    std::cerr << "bench_exo_view: error: " << presented << " of " << args.frames
              << " frames were presented\n";
    return 1;
  }
  return 0;
}
