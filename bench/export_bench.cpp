// Dataset export speed and memory (paper M.3, docs/BENCHMARKS.md "Dataset export").
//
//   bench_export MINUTES EPISODES WORKDIR [FORMATS] [--camera N]
//
// Generates EPISODES synthetic teleoperation episodes (condition T) totalling MINUTES of
// recording with the project's own writers, as the recorder lays them out: human_encoders,
// robot_encoders and robot_commands at 1 kHz, wrist_pose at 200 Hz, the fisheye at 30 fps,
// N x N (800 unless --camera) noisy frames (drivers/synthetic/noisy_frame: gradient, moving
// disc, per-pixel grain, what the synthetic source draws) encoded to fisheye.mp4 by the
// recorder's FragmentedMp4Writer; each registered in a catalog as a complete teleoperation
// episode. They are cached in WORKDIR/episodes-<minutes>min-<episodes>ep-<N>px and reused by
// later runs with the same arguments.
//
// Then, for each format (FORMATS: comma-separated, default lerobot,act,robomimic,zarr), one
// fresh child process (fork + exec of this binary) runs export_dataset with the default sample
// options (30 fps, 224x224 RGB, condition T: robot encoders as the state, recorded commands),
// so peak RSS (wait4's ru_maxrss) is that export's alone. The dataset is deleted afterwards.
// Prints one JSON object:
//   {recorded_s, episodes, camera_px, formats: {fmt: {wall_s, realtime_factor, cpu_s,
//    peak_rss_mb, frames, bytes}}}
// wall_s is export_dataset's call in the child (process start-up not included);
// realtime_factor = recorded_s / wall_s; cpu_s is the child's user + system time.
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/pipelines/export/dataset_export.hpp"
#include "core/catalog/catalog.hpp"
#include "core/episode/episode_writer.hpp"
#include "core/samples/stream_schema.hpp"
#include "core/storage/data_root.hpp"
#include "core/storage/episode_store.hpp"
#include "core/video/video_writer.hpp"
#include "drivers/synthetic/noisy_frame.hpp"

namespace fs = std::filesystem;
using namespace seedumi;

namespace {

constexpr TimeNs kMs = 1'000'000;
constexpr TimeNs kSecond = 1'000'000'000;
constexpr TimeNs kRealtimeBase = 1'781'240'000'000'000'000;  // the episodes' wall clock
constexpr const char* kSession = "bench-export";
constexpr const char* kReadyFile = "ready.json";
constexpr const char* kTask = "screw_driving";  // LeRobot needs a task string per episode

int usage() {
  std::cerr << "usage: bench_export MINUTES EPISODES WORKDIR [lerobot,act,robomimic,zarr] "
               "[--camera N]\n";
  return 2;
}

// One teleoperation episode of `duration` ns; values are smooth functions of time (the
// sampler's interpolation does real work), frames the synthetic source's noisy picture.
void write_episode(const fs::path& folder, const std::string& uid, TimeNs origin,
                   TimeNs realtime_origin, TimeNs duration, int camera, std::uint64_t seed) {
  fs::create_directories(folder);
  EpisodeHeader h;
  h.episode_uid = uid;
  h.session_uid = kSession;
  h.kind = std::string(episode_kind_name(EpisodeKind::Teleoperation));
  h.task = kTask;
  h.rig = "bench";
  h.start_anchor = ClockAnchor{origin, realtime_origin};
  const std::vector<StreamSchema> schemas{
      schema_for(StreamKind::HumanEncoders), schema_for(StreamKind::RobotEncoders),
      schema_for(StreamKind::RobotCommands), schema_for(StreamKind::WristPose),
      schema_for(StreamKind::Fisheye)};
  EpisodeFileWriter writer(folder / kEpisodeFile, h, schemas);
  VideoEncoderConfig vc;
  vc.width = camera;
  vc.height = camera;
  FragmentedMp4Writer video(folder / kVideoFile, vc);

  ColumnBatch human(writer.streams()[0]);
  ColumnBatch robot(writer.streams()[1]);
  ColumnBatch commands(writer.streams()[2]);
  ColumnBatch poses(writer.streams()[3]);
  ColumnBatch frames(writer.streams()[4]);
  std::vector<std::uint8_t> bgr(static_cast<std::size_t>(camera) * camera * 3);
  std::uint64_t rng = seed | 1;
  std::uint32_t seq = 0;
  std::uint64_t frame_index = 0;
  TimeNs next_frame = 5 * kMs;
  TimeNs next_pose = 1 * kMs;
  // One second at a time, as the recorder's writer thread appends its queues.
  for (TimeNs block = 0; block < duration; block += kSecond) {
    const TimeNs block_end = std::min(block + kSecond, duration);
    for (TimeNs t = block; t < block_end; t += kMs) {
      const double s = static_cast<double>(t) * 1e-9;
      EncoderSample e;
      e.t = {kNoDeviceTime, origin + t};
      e.seq = seq++;
      EncoderSample r = e;
      JointCommandSample c;
      c.t = {kNoDeviceTime, origin + t + 200'000};
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const double phase = 0.3 * static_cast<double>(j);
        e.angle_rad[j] = 0.6 * std::sin(1.3 * s + phase);
        r.angle_rad[j] = 0.6 * std::sin(1.3 * (s - 0.05) + phase);
        c.position_rad[j] = 0.6 * std::sin(1.3 * s + phase) * 1.1;
      }
      append_row(human, e);
      append_row(robot, r);
      append_row(commands, c);
    }
    for (; next_pose < block_end; next_pose += 5 * kMs) {
      const double s = static_cast<double>(next_pose) * 1e-9;
      PoseSample p;
      p.t = {kNoDeviceTime, origin + next_pose};
      p.position_m = {0.1 * std::sin(0.5 * s), 0.05 * std::cos(0.4 * s), 0.3 + 0.02 * s / 60.0};
      const double a = 0.25 * std::sin(0.3 * s);
      p.orientation_wxyz = {std::cos(a / 2), 0.0, 0.0, std::sin(a / 2)};
      append_row(poses, p);
    }
    for (; next_frame < block_end; ++frame_index) {
      const TimeNs t = next_frame;
      draw_noisy_frame(bgr.data(), camera, camera, static_cast<double>(t) * 1e-9, 8, rng);
      FrameSample f;
      f.t = {kNoDeviceTime, origin + t};
      f.frame_index = frame_index;
      f.width = camera;
      f.height = camera;
      append_row(frames, f, video.write_frame(bgr.data(), camera, camera, origin + t));
      next_frame = 5 * kMs + static_cast<TimeNs>(
                                 std::llround(static_cast<double>(frame_index + 1) * 1e9 / 30.0));
    }
    writer.append(0, human);
    writer.append(1, robot);
    writer.append(2, commands);
    writer.append(3, poses);
    writer.append(4, frames);
    for (ColumnBatch* b : {&human, &robot, &commands, &poses, &frames}) b->clear();
  }
  video.finish();
  EpisodeFooter footer;
  footer.end_monotonic_ns = origin + duration;
  footer.end_realtime_ns = realtime_origin + duration;
  writer.close(footer);
}

// The cached data root for these arguments; generated when absent or incomplete.
fs::path ensure_episodes(const fs::path& workdir, double minutes, int episodes, int camera) {
  std::ostringstream name;
  name << "episodes-" << minutes << "min-" << episodes << "ep-" << camera << "px";
  const fs::path root_dir = workdir / name.str();
  if (fs::exists(root_dir / kReadyFile)) return root_dir;
  fs::remove_all(root_dir);
  const DataRoot root(root_dir);
  root.ensure_writable();
  const auto t0 = std::chrono::steady_clock::now();
  const TimeNs total = static_cast<TimeNs>(std::llround(minutes * 60.0 * 1e9));
  {
    Catalog catalog(root.catalog_path());
    catalog.create_session({kSession, kRealtimeBase, std::nullopt, "bench", "bench", ""});
    TimeNs origin = 1'000 * kSecond;
    TimeNs realtime = kRealtimeBase;
    TimeNs written = 0;
    for (int i = 0; i < episodes; ++i) {
      // Equal shares; the last one takes the rounding.
      const TimeNs duration = i + 1 == episodes ? total - written : total / episodes;
      char uid[64];
      std::snprintf(uid, sizeof uid, "bench-%04d", i);
      const std::string relative = std::string("episodes/") + kSession + "/" + uid;
      EpisodeRecord r;
      r.uid = uid;
      r.session_uid = kSession;
      r.kind = EpisodeKind::Teleoperation;
      r.task = kTask;
      r.started_ns = realtime;
      r.relative_path = relative;
      catalog.begin_episode(r);
      write_episode(root_dir / relative, uid, origin, realtime, duration, camera,
                    0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(i));
      catalog.finish_episode(uid, EpisodeStatus::Complete, realtime + duration, relative);
      written += duration;
      origin += duration + kSecond;
      realtime += duration + kSecond;
    }
  }
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "bench_export: generated " << episodes << " episodes (" << minutes << " min, "
            << camera << "x" << camera << ") in " << gen_s << " s\n";
  std::ofstream(root_dir / kReadyFile) << nlohmann::json{{"minutes", minutes},
                                                         {"episodes", episodes},
                                                         {"camera_px", camera},
                                                         {"generate_s", gen_s}}
                                              .dump()
                                       << '\n';
  return root_dir;
}

// Child: one export, its figures written to `result` as JSON.
int export_one(const std::string& format_name, const fs::path& root_dir, const fs::path& out,
               const fs::path& result) {
  try {
    const auto format = export_format_from_name(format_name);
    if (!format) {
      std::cerr << "bench_export: unknown format " << format_name << "\n";
      return 2;
    }
    const DataRoot root(root_dir);
    Catalog catalog(root.catalog_path());
    DatasetExportOptions o;
    o.format = *format;
    o.condition = ExportCondition::T;
    o.out = out;
    const auto t0 = std::chrono::steady_clock::now();
    const DatasetExportReport report = export_dataset(root, catalog, o);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream(result) << nlohmann::json{{"status",
                                             std::string(export_status_name(report.status))},
                                            {"wall_s", wall_s},
                                            {"frames", report.frames},
                                            {"bytes", report.bytes},
                                            {"episodes", report.episodes.size()}}
                                 .dump()
                          << '\n';
    return report.status == ExportStatus::Complete ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "bench_export: " << format_name << ": " << e.what() << "\n";
    return 1;
  }
}

// Rounded to `per_unit` steps per unit (100: two decimals), printed short.
double rounded(double v, double per_unit) {
  return std::round(v * per_unit) / per_unit;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 5 && args[0] == "--export-one")
    return export_one(args[1], args[2], args[3], args[4]);

  int camera = 800;
  for (auto it = args.begin(); it != args.end();) {
    if (*it == "--camera" && it + 1 != args.end()) {
      camera = std::stoi(*(it + 1));
      it = args.erase(it, it + 2);
    } else {
      ++it;
    }
  }
  if (args.size() < 3 || args.size() > 4) return usage();
  const double minutes = std::stod(args[0]);
  const int episodes = std::stoi(args[1]);
  const fs::path workdir = fs::absolute(args[2]);
  std::vector<std::string> formats{"lerobot", "act", "robomimic", "zarr"};
  if (args.size() == 4) {
    formats.clear();
    std::stringstream list(args[3]);
    for (std::string f; std::getline(list, f, ',');)
      if (!f.empty()) formats.push_back(f);
  }
  if (!(minutes > 0) || episodes < 1 || camera < 16) return usage();

  fs::create_directories(workdir);
  const fs::path root_dir = ensure_episodes(workdir, minutes, episodes, camera);
  const double recorded_s = minutes * 60.0;
  const std::string self = fs::read_symlink("/proc/self/exe").string();

  nlohmann::json out{{"recorded_s", recorded_s},
                     {"episodes", episodes},
                     {"camera_px", camera},
                     {"formats", nlohmann::json::object()}};
  int failures = 0;
  for (const std::string& format : formats) {
    const fs::path dataset = root_dir / "datasets" / format;
    const fs::path result = root_dir / ("result-" + format + ".json");
    fs::remove_all(dataset);
    fs::remove(result);
    fs::create_directories(dataset.parent_path());
    std::cout.flush();
    const pid_t pid = ::fork();
    if (pid < 0) {
      std::perror("fork");
      return 1;
    }
    if (pid == 0) {
      ::execl(self.c_str(), self.c_str(), "--export-one", format.c_str(), root_dir.c_str(),
              dataset.c_str(), result.c_str(), static_cast<char*>(nullptr));
      std::perror("execl");
      ::_exit(127);
    }
    int status = 0;
    rusage usage{};
    ::wait4(pid, &status, 0, &usage);
    nlohmann::json f;
    std::ifstream in(result);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !in) {
      ++failures;
      out["formats"][format] = {{"error", "the export failed (see stderr)"}};
      fs::remove_all(dataset);
      continue;
    }
    const nlohmann::json r = nlohmann::json::parse(in);
    const double wall_s = r["wall_s"];
    const double cpu_s =
        static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
        1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    out["formats"][format] = {
        {"wall_s", rounded(wall_s, 100)},
        {"realtime_factor", rounded(recorded_s / wall_s, 10)},
        {"cpu_s", rounded(cpu_s, 100)},
        {"peak_rss_mb", rounded(static_cast<double>(usage.ru_maxrss) / 1024.0, 10)},
        {"frames", r["frames"]},
        {"bytes", r["bytes"]}};
    fs::remove_all(dataset);
    fs::remove(result);
  }
  std::cout << out.dump() << std::endl;
  return failures == 0 ? 0 : 1;
}
