// Review performance on a long episode: records one (default 5 minutes: both
// exoskeleton units, commands and joint state at 1 kHz, pose at 200 Hz, the
// 800x800 noisy fisheye at 30 fps) through the recording controller and the
// recorder, fed by the paced synthetic feed (real-rate timestamps, delivered
// as fast as the recorder takes them), then times opening it for review and
// 100 seeks to random times, each decoding the frame on screen there.
// Goals (issue 5): open <= 0.5 s, seek <= 50 ms.
//   build/bench/bench_review [--seconds 300] [--seeks 100] [--opens 5] [--data DIR] [--keep]
// --keep leaves the data root (and reuses an episode already recorded there).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "core/errors.hpp"
#include "core/recorder/recording_controller.hpp"
#include "core/review/paced_feed.hpp"
#include "core/review/review_episode.hpp"
#include "drivers/synthetic/noisy_frame.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
  };
  return {{"count", v.size()},
          {"median", at(0.5)},
          {"p95", at(0.95)},
          {"max", v.empty() ? 0.0 : v.back()}};
}

fs::path record_episode(const fs::path& data, double seconds) {
  EpisodeStore store{DataRoot(data)};
  Catalog catalog(store.root().catalog_path());
  for (const EpisodeRecord& e : catalog.list_episodes()) {
    if (!e.relative_path.empty() && e.ended_ns &&
        double(*e.ended_ns - e.started_ns) * 1e-9 >= 0.0) {
      // Reuse only an episode of the asked length.
      ReviewEpisode probe = ReviewEpisode::open(data / e.relative_path);
      if (std::abs(double(probe.duration_ns()) * 1e-9 - seconds) < 1.0)
        return data / e.relative_path;
    }
  }
  StreamHub hub;
  RecordingController ctl(store, catalog, hub, RecorderOptions{}, "bench", "paced-synthetic");
  ctl.start_episode({});
  PacedFeedSpec spec;
  spec.duration_ns = static_cast<TimeNs>(seconds * 1e9);
  std::uint64_t rng = 0x9e3779b97f4a7c15ull;
  spec.painter = [&rng](std::uint8_t* bgr, int w, int h, std::int64_t, double t_s) {
    draw_noisy_frame(bgr, w, h, t_s, 6, rng);
  };
  const auto t0 = std::chrono::steady_clock::now();
  feed_paced_episode(hub, ctl.current_started_monotonic_ns() + 1'000'000, spec, [&](double f) {
    std::cerr << "\rrecording " << int(f * 100.0) << "% (" << int(ms_since(t0) / 1000.0) << " s)"
              << std::flush;
    return true;
  });
  const EpisodeSummary s = ctl.stop_episode();
  std::cerr << "\n";
  if (!s.error.empty()) throw IoError("recording failed: " + s.error);
  return s.folder;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 300.0;
  int seeks = 100;
  int opens = 5;
  bool keep = false;
  fs::path data = fs::temp_directory_path() / "seedumi-bench-review";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--keep")
      keep = true;
    else if (i + 1 < argc && a == "--seconds")
      seconds = std::stod(argv[++i]);
    else if (i + 1 < argc && a == "--seeks")
      seeks = std::stoi(argv[++i]);
    else if (i + 1 < argc && a == "--opens")
      opens = std::max(1, std::stoi(argv[++i]));
    else if (i + 1 < argc && a == "--data")
      data = argv[++i];
    else {
      std::cerr << "bench_review: unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    if (!keep) fs::remove_all(data);
    const auto t_rec = std::chrono::steady_clock::now();
    const fs::path folder = record_episode(data, seconds);
    const double record_s = ms_since(t_rec) / 1000.0;
    std::uint64_t bytes = 0;
    for (const auto& e : fs::directory_iterator(folder))
      bytes += e.is_regular_file() ? e.file_size() : 0;

    // Open `opens` times: the files were just written (or read by the
    // previous open), so they are in the page cache each time (what a
    // reviewer opening a recent episode gets). The previous episode is freed
    // before the clock starts. "open" is ReviewEpisode::open: manifest sizes,
    // both encoder streams in memory (what the traces and the discrepancy
    // show), frame table, marks and the video index; the robot joint state
    // (read on first use) is timed apart.
    std::vector<double> open_ms;
    std::vector<double> tables_ms;
    std::vector<double> video_ms;
    std::vector<double> joint_state_ms;
    std::optional<ReviewEpisode> ep;
    for (int i = 0; i < opens; ++i) {
      ep.reset();
      const auto t0 = std::chrono::steady_clock::now();
      ep.emplace(ReviewEpisode::open(folder));
      open_ms.push_back(ms_since(t0));
      tables_ms.push_back(ep->open_timings().tables_ms);
      video_ms.push_back(ep->open_timings().video_ms);
      const auto t1 = std::chrono::steady_clock::now();
      if (ep->track(ReviewTrack::RobotJointState) == nullptr) {
        throw FormatError("no robot joint state: " +
                          ep->track_problem(ReviewTrack::RobotJointState));
      }
      joint_state_ms.push_back(ms_since(t1));
    }
    std::mt19937_64 gen(7);
    std::uniform_int_distribution<TimeNs> pick(0, ep->duration_ns() - 1);
    std::vector<double> seek_ms;
    std::int64_t wrong = 0;
    for (int i = 0; i < seeks; ++i) {
      const TimeNs t = pick(gen);
      const auto t0 = std::chrono::steady_clock::now();
      const auto index = ep->frame_at(t);
      const DecodedFrame f = ep->decode_frame(*index);
      seek_ms.push_back(ms_since(t0));
      if (f.index != ep->frames()[*index].frame_index) ++wrong;
    }
    const nlohmann::json out{
        {"benchmark", "review_open_seek"},
        {"episode_seconds", double(ep->duration_ns()) * 1e-9},
        {"episode_bytes", bytes},
        {"rows_human_encoders", ep->track(ReviewTrack::HumanEncoders)->rows()},
        {"frames", ep->frames().size()},
        {"record_wall_s", record_s},
        {"open_ms", stats(open_ms)},
        {"open_parts_ms", {{"tables", stats(tables_ms)}, {"video_index", stats(video_ms)}}},
        {"joint_state_first_use_ms", stats(joint_state_ms)},
        {"seek_ms", stats(seek_ms)},
        {"seeks_wrong_frame", wrong},
        {"goals_ms", {{"open", 500}, {"seek", 50}}}};
    std::cout << out.dump(2) << std::endl;
    if (!keep) fs::remove_all(data);
    return wrong == 0 ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "bench_review: error: " << e.what() << "\n";
    return 1;
  }
}
