// Live-trace redraw: TraceView (first/min/max/last per pixel column) against
// QCustomPlot fed the raw samples (adaptive sampling on), same run, same data,
// same window, same size. 40 channels (20 human + 20 robot) at 1 kHz in a 10 s
// window; each frame, as at 60 fps, ~16.7 ms of new rows arrive, the view
// takes them in and repaints fully into a QImage.
//
//   QT_QPA_PLATFORM=offscreen build-studio/bench/bench_trace_redraw [--frames N]
//       [--png-dir DIR]
//
// QCustomPlot is timed in two layouts: `small_multiples` (20 axis rects of
// 2 graphs, the picture TraceView draws) and `one_plot` (all 40 graphs in one
// axis rect). Both get replot() plus render() into the image; TraceView gets
// refresh() plus render(). QCustomPlot is set up at its fastest for this
// picture, as TraceView is: adaptive sampling on (it reduces the raw samples
// to a few per pixel column itself) and 1-px lines without antialiasing, as
// TraceView's (1.0-1.3x faster than its antialiased default). Its
// phFastPolylines hint was tried and left off: 1.3-1.4x slower here (many
// short segments). --rounds N repeats the whole comparison
// (the machine is shared: a second round shows how much the figures move).
// Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <QApplication>
#include <QImage>
#include <QPainter>

#include <qcustomplot.h>

#include "widgets/trace_colors.hpp"
#include "widgets/trace_view.hpp"

using namespace seedumi;

namespace {

constexpr int kJoints = 20;
constexpr int kGridColumns = 4;
constexpr std::int64_t kSamplePeriodNs = 1'000'000;  // 1 kHz
constexpr std::int64_t kWindowNs = 10'000'000'000;   // 10 s
constexpr double kFrameRateHz = 60.0;
constexpr double kLowerRad = -0.4;
constexpr double kUpperRad = 1.8;

// The same 1 kHz rows for both plots, computed before any timing: smooth
// grasp-like motion per joint plus encoder noise, the robot side falling short
// of the human one.
class SyntheticRows {
 public:
  explicit SyntheticRows(std::int64_t rows)
      : rows_(rows), values_(std::size_t(rows) * 2 * kJoints) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.004);
    for (std::int64_t r = 0; r < rows; ++r) {
      const double t_s = double(r) * 1e-3;
      for (int j = 0; j < kJoints; ++j) {
        const double human = 0.7 + 0.6 * std::sin(2.0 * M_PI * t_s / (3.0 + 0.1 * j) + j);
        at(TraceSide::Human, r, j) = float(human + noise(rng));
        at(TraceSide::Robot, r, j) = float(0.1 + 0.8 * human + noise(rng));
      }
    }
  }
  // Row r is stamped r * kSamplePeriodNs.
  float value(TraceSide side, std::int64_t row, int joint) const {
    return values_[index(side, std::min(row, rows_ - 1), joint)];
  }
  const float* row(TraceSide side, std::int64_t row) const {
    return &values_[index(side, std::min(row, rows_ - 1), 0)];
  }

 private:
  std::size_t index(TraceSide side, std::int64_t row, int joint) const {
    return (std::size_t(row) * 2 + std::size_t(side)) * kJoints + std::size_t(joint);
  }
  float& at(TraceSide side, std::int64_t row, int joint) {
    return values_[index(side, row, joint)];
  }
  std::int64_t rows_;
  std::vector<float> values_;
};

// TraceSource over SyntheticRows up to a clock the bench advances each frame.
class BenchSource final : public TraceSource {
 public:
  explicit BenchSource(const SyntheticRows& rows) : rows_(rows) {}
  std::int64_t now_ns() const override { return now_ns_; }
  TraceSamples samples_since(TraceSide side, std::int64_t since_ns) const override {
    TraceSamples out;
    out.width = kJoints;
    const std::int64_t first =
        std::max<std::int64_t>(0, (since_ns + kSamplePeriodNs - 1) / kSamplePeriodNs);
    const std::int64_t end = now_ns_ / kSamplePeriodNs + 1;  // rows with t <= now
    out.t_ns.reserve(std::size_t(std::max<std::int64_t>(0, end - first)));
    for (std::int64_t r = first; r < end; ++r) {
      out.t_ns.push_back(r * kSamplePeriodNs);
      const float* v = rows_.row(side, r);
      out.values.insert(out.values.end(), v, v + kJoints);
    }
    return out;
  }
  std::int64_t now_ns_ = 0;

 private:
  const SyntheticRows& rows_;
};

std::vector<TraceChannel> channels() {
  static const char* fingers[] = {"thumb", "index", "middle", "ring", "little"};
  static const char* joints[] = {"mcp_abd", "mcp", "pip", "dip"};
  std::vector<TraceChannel> out;
  for (int j = 0; j < kJoints; ++j) {
    out.push_back(
        {QStringLiteral("%1_%2").arg(fingers[j / 4], joints[j % 4]), kLowerRad, kUpperRad});
  }
  return out;
}

enum class QcpLayout { SmallMultiples = 0, OnePlot };

// QCustomPlot holding the raw rows of the last 10 s in 40 graphs.
class QcpTraces {
 public:
  QcpTraces(QcpLayout layout, QSize size, const SyntheticRows& rows) : rows_(rows) {
    plot_.setAttribute(Qt::WA_DontShowOnScreen);
    plot_.resize(size);
    plot_.show();  // delivers the resize: QCustomPlot sizes its paint buffers there
    QApplication::processEvents();
    plot_.plotLayout()->clear();
    plot_.setNotAntialiasedElements(QCP::aeAll);
    const int rects = layout == QcpLayout::SmallMultiples ? kJoints : 1;
    for (int i = 0; i < rects; ++i) {
      auto* rect = new QCPAxisRect(&plot_);
      plot_.plotLayout()->addElement(i / kGridColumns, i % kGridColumns, rect);
      if (layout == QcpLayout::SmallMultiples) {
        // Small multiples read like TraceView's: no tick labels, fixed joint range.
        for (QCPAxis* axis : rect->axes()) {
          axis->setTickLabels(false);
          axis->setTicks(false);
        }
      }
      rect->axis(QCPAxis::atLeft)->setRange(kLowerRad, kUpperRad);
      rects_.push_back(rect);
    }
    for (int j = 0; j < kJoints; ++j) {
      QCPAxisRect* rect =
          rects_[static_cast<std::size_t>(layout == QcpLayout::SmallMultiples ? j : 0)];
      for (const TraceSide side : {TraceSide::Robot, TraceSide::Human}) {
        QCPGraph* g = plot_.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
        g->setAdaptiveSampling(true);
        g->setPen(
            QPen(side == TraceSide::Human ? trace_colors::human() : trace_colors::robot(), 1));
        graphs_.push_back({g, side, j});
      }
    }
  }

  // Appends the rows up to now_ns, drops those older than the window, moves the range.
  void advance(std::int64_t now_ns) {
    const std::int64_t end = now_ns / kSamplePeriodNs + 1;
    if (end <= next_row_) return;
    QVector<double> keys;
    for (std::int64_t r = next_row_; r < end; ++r) keys.push_back(double(r) * 1e-3);
    QVector<double> values(keys.size());
    const double t_min_s = double(now_ns - kWindowNs) * 1e-9;
    for (const Graph& g : graphs_) {
      for (std::int64_t r = next_row_; r < end; ++r)
        values[int(r - next_row_)] = rows_.value(g.side, r, g.joint);
      g.graph->addData(keys, values, true);
      g.graph->data()->removeBefore(t_min_s);
    }
    for (QCPAxisRect* rect : rects_) {
      rect->axis(QCPAxis::atBottom)->setRange(t_min_s, double(now_ns) * 1e-9);
    }
    next_row_ = end;
  }
  void draw(QImage& image) {
    plot_.replot(QCustomPlot::rpQueuedRefresh);  // draws every layer into its buffer
    image.fill(Qt::white);
    plot_.render(&image);  // paintEvent: the buffers onto the image
  }
  QCustomPlot& widget() { return plot_; }

 private:
  struct Graph {
    QCPGraph* graph;
    TraceSide side;
    int joint;
  };
  const SyntheticRows& rows_;
  QCustomPlot plot_;
  std::vector<QCPAxisRect*> rects_;
  std::vector<Graph> graphs_;
  std::int64_t next_row_ = 0;
};

struct Stats {
  double median_ms = 0, p95_ms = 0, mean_ms = 0, max_ms = 0;
};

Stats stats_of(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Stats s;
  const auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * double(ms.size())))];
  };
  s.median_ms = at(0.5);
  s.p95_ms = at(0.95);
  s.max_ms = ms.back();
  for (double v : ms) s.mean_ms += v / double(ms.size());
  return s;
}

// Frame f is at 10 s (a full window already buffered) + f / 60 s.
std::int64_t frame_now_ns(int frame) {
  return kWindowNs + static_cast<std::int64_t>(double(frame) * 1e9 / kFrameRateHz);
}

struct FrameTimes {
  std::vector<double> total_ms;   // taking in the new rows and repainting, wall clock
  std::vector<double> ingest_ms;  // taking in the new rows alone
  // CPU time of the whole process (Qt's raster engine hands large fills to a
  // thread pool): on a shared machine it shows the work, where the wall clock
  // also shows the waiting for a core.
  std::vector<double> cpu_ms;
};

double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// The shared machine's load when the run ends (/proc/loadavg), to read the wall times by.
double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  in >> load;
  return load;
}

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

template <typename Ingest, typename Draw>
FrameTimes time_frames(int warmup, int frames, Ingest&& ingest, Draw&& draw) {
  FrameTimes times;
  for (int f = 0; f < warmup + frames; ++f) {
    const double cpu0 = process_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    ingest(f);
    const auto t1 = std::chrono::steady_clock::now();
    draw();
    const auto t2 = std::chrono::steady_clock::now();
    const double cpu1 = process_cpu_ms();
    if (f < warmup) continue;
    times.cpu_ms.push_back(cpu1 - cpu0);
    times.total_ms.push_back(ms_between(t0, t2));
    times.ingest_ms.push_back(ms_between(t0, t1));
  }
  return times;
}

std::string json(const FrameTimes& t) {
  const Stats total = stats_of(t.total_ms);
  return "{\"median_ms\": " + std::to_string(total.median_ms) +
         ", \"p95_ms\": " + std::to_string(total.p95_ms) +
         ", \"mean_ms\": " + std::to_string(total.mean_ms) +
         ", \"max_ms\": " + std::to_string(total.max_ms) +
         ", \"ingest_median_ms\": " + std::to_string(stats_of(t.ingest_ms).median_ms) +
         ", \"cpu_median_ms\": " + std::to_string(stats_of(t.cpu_ms).median_ms) +
         ", \"cpu_p95_ms\": " + std::to_string(stats_of(t.cpu_ms).p95_ms) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  int frames = 300;
  int rounds = 2;
  std::filesystem::path png_dir;
  bool with_qcustomplot = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--traceview-only") {
      with_qcustomplot = false;  // for profiling TraceView alone
    } else if (arg == "--frames" && i + 1 < argc) {
      frames = std::max(10, std::atoi(argv[++i]));
    } else if (arg == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--png-dir" && i + 1 < argc) {
      png_dir = argv[++i];
    } else {
      std::cerr << "usage: bench_trace_redraw [--frames N] [--rounds N] [--png-dir DIR] "
                   "[--traceview-only]\n";
      return 2;
    }
  }
  constexpr int kWarmupFrames = 20;
  const SyntheticRows rows(frame_now_ns(kWarmupFrames + frames) / kSamplePeriodNs + 2);
  std::cout << "{\"bench\": \"trace_redraw\", \"channels\": " << 2 * kJoints
            << ", \"rate_hz\": 1000, \"window_s\": 10, \"frame_rate_hz\": " << kFrameRateHz
            << ", \"frames\": " << frames << ", \"rounds\": " << rounds << ", \"platform\": \""
            << QGuiApplication::platformName().toStdString() << "\", \"sizes\": [";
  const QSize sizes[] = {{820, 520}, {1280, 800}};
  bool first_size = true;
  for (int round = 0; round < rounds; ++round) {
    for (const QSize size : sizes) {
      QImage image(size, QImage::Format_ARGB32_Premultiplied);
      const std::string tag = std::to_string(size.width()) + "x" + std::to_string(size.height());

      BenchSource source(rows);
      TraceView view(channels(), kGridColumns);
      view.setAttribute(Qt::WA_DontShowOnScreen);
      view.resize(size);
      view.show();
      QApplication::processEvents();
      source.now_ns_ = frame_now_ns(0);
      view.setSource(&source);
      const FrameTimes trace_times = time_frames(
          kWarmupFrames, frames,
          [&](int f) {
            source.now_ns_ = frame_now_ns(f);
            view.refresh();
          },
          [&] { view.render(&image); });
      if (!png_dir.empty() && round == 0) {
        // The last frame as timed, then the other arrangement and a focused joint, to look at.
        const auto save = [&](const std::string& name) {
          view.render(&image);
          image.save(QString::fromStdString((png_dir / (name + "-" + tag + ".png")).string()));
        };
        save("traceview");
        view.setArrangement(TraceArrangement::SideBySide);
        save("traceview-side_by_side");
        view.focusChannel(6);
        save("traceview-side_by_side-focus");
        view.setArrangement(TraceArrangement::Overlaid);
        view.showAllChannels();
      }

      FrameTimes qcp[2];
      for (const QcpLayout layout : {QcpLayout::SmallMultiples, QcpLayout::OnePlot}) {
        if (!with_qcustomplot) break;
        QcpTraces plot(layout, size, rows);
        plot.advance(frame_now_ns(0));
        qcp[int(layout)] = time_frames(
            kWarmupFrames, frames, [&](int f) { plot.advance(frame_now_ns(f)); },
            [&] { plot.draw(image); });
        if (!png_dir.empty() && round == 0) {
          image.save(QString::fromStdString(
              (png_dir /
               ("qcustomplot-" +
                std::string(layout == QcpLayout::OnePlot ? "one_plot" : "small_multiples") + "-" +
                tag + ".png"))
                  .string()));
        }
      }
      const double tv_median_ms = stats_of(trace_times.total_ms).median_ms;
      std::cout << (first_size ? "" : ", ") << "{\"round\": " << round + 1 << ", \"size\": \""
                << tag << "\", \"traceview\": " << json(trace_times);
      if (with_qcustomplot) {
        std::cout << ", \"qcustomplot_small_multiples\": " << json(qcp[0])
                  << ", \"qcustomplot_one_plot\": " << json(qcp[1])
                  << ", \"ratio_median_qcp_small_multiples_over_traceview\": "
                  << stats_of(qcp[0].total_ms).median_ms / tv_median_ms
                  << ", \"ratio_median_qcp_one_plot_over_traceview\": "
                  << stats_of(qcp[1].total_ms).median_ms / tv_median_ms
                  << ", \"ratio_cpu_median_qcp_small_multiples_over_traceview\": "
                  << stats_of(qcp[0].cpu_ms).median_ms / stats_of(trace_times.cpu_ms).median_ms
                  << ", \"ratio_cpu_median_qcp_one_plot_over_traceview\": "
                  << stats_of(qcp[1].cpu_ms).median_ms / stats_of(trace_times.cpu_ms).median_ms;
      }
      std::cout << "}" << std::flush;
      first_size = false;
    }
  }
  std::cout << "], \"load_average_1min_after\": " << load_average_1min() << "}" << std::endl;
  return 0;
}
