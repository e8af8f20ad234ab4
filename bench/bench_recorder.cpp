// Sustained recording: 2 x 20 encoder channels at 1 kHz, commands and joint
// state at 1 kHz, wrist pose at 200 Hz and the 800x800 fisheye at 30 fps for
// --seconds (default 60). Reports drops per stream, recorder CPU (process CPU
// while recording minus the same source running without a recorder, measured
// in this run), bytes on disk per minute, and stop-to-ready over short episodes.
//   build/bench/bench_recorder [--seconds 60] [--cycles 10] [--data DIR]
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "core/recorder/recording_controller.hpp"
#include "drivers/synthetic/synthetic_source.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::uint64_t folder_bytes(const fs::path& dir) {
  std::uint64_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) total += e.file_size();
  }
  return total;
}

void sleep_s(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60;
  int cycles = 10;
  fs::path data = fs::temp_directory_path() / "seedumi-bench-recorder";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds")
      seconds = std::stod(argv[i + 1]);
    else if (a == "--cycles")
      cycles = std::stoi(argv[i + 1]);
    else if (a == "--data")
      data = argv[i + 1];
  }
  fs::remove_all(data);
  EpisodeStore store{DataRoot(data)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  SyntheticSource source(SyntheticSourceConfig{}, hub);
  RecordingController ctl(store, catalog, hub, RecorderOptions{}, "bench", "synthetic");
  source.start();
  sleep_s(1.0);  // let the source settle

  // Baseline: the source alone, same duration.
  const double base_wall_s = std::min(seconds, 20.0);
  double cpu0 = process_cpu_s();
  sleep_s(base_wall_s);
  const double source_cpu_per_s = (process_cpu_s() - cpu0) / base_wall_s;

  cpu0 = process_cpu_s();
  const TimeNs t0 = monotonic_now_ns();
  ctl.start_episode({});
  sleep_s(seconds);
  const auto summary = ctl.stop_episode();
  const double wall_s = double(monotonic_now_ns() - t0) * 1e-9;
  const double total_cpu_per_s = (process_cpu_s() - cpu0) / wall_s;
  const auto bytes = folder_bytes(summary.folder);

  nlohmann::json streams = nlohmann::json::array();
  std::uint64_t total_dropped = 0;
  for (const auto& s : summary.streams) {
    streams.push_back({{"stream", s.stream},
                       {"received", s.received},
                       {"written", s.written},
                       {"dropped", s.dropped}});
    total_dropped += s.dropped;
  }

  // Stop-to-ready: stop one episode, start the next at once.
  std::vector<double> ready_ms;
  for (int c = 0; c < cycles; ++c) {
    ctl.start_episode({});
    sleep_s(1.0);
    const TimeNs stop_at = monotonic_now_ns();
    ctl.stop_episode();
    ctl.start_episode({});  // ready means: the next episode is recording
    ready_ms.push_back(double(monotonic_now_ns() - stop_at) * 1e-6);
    ctl.stop_episode();
  }
  source.stop();
  std::sort(ready_ms.begin(), ready_ms.end());

  const nlohmann::json out{{"benchmark", "recorder_sustained"},
                           {"seconds", seconds},
                           {"streams", streams},
                           {"total_dropped", total_dropped},
                           {"episode_status", episode_status_name(summary.status)},
                           {"error", summary.error},
                           {"source_cpu_cores", source_cpu_per_s},
                           {"recording_cpu_cores", total_cpu_per_s},
                           {"recorder_cpu_cores", total_cpu_per_s - source_cpu_per_s},
                           {"bytes_on_disk", bytes},
                           {"mb_per_minute", double(bytes) / 1e6 / wall_s * 60.0},
                           {"stop_to_ready_ms",
                            {{"cycles", cycles},
                             {"median", ready_ms.empty() ? 0.0 : ready_ms[ready_ms.size() / 2]},
                             {"max", ready_ms.empty() ? 0.0 : ready_ms.back()}}}};
  std::cout << out.dump(2) << std::endl;
  fs::remove_all(data);
  return total_dropped == 0 ? 0 : 1;
}
