// Teleoperation latency (docs/TELEOP.md, docs/BENCHMARKS.md "Teleoperation latency").
//
//   bench_teleop [SECONDS] [--transport-ms T] [--servo-ms S] [--hidden N]
//
// Runs the teleoperation loop (app/pipelines/teleop/) live on the simulated rig for SECONDS
// (default 10): the virtual operator's exoskeleton at 1 kHz -> a learned mapping -> the command
// guard -> the sim hand, whose commands cross the modelled host -> hand link (T ms, default 2)
// and servo delay (S ms, default 3). The mapping is a dense MLP of the calibration's default
// size (two hidden layers of N = 256) on the K = 4 history features, trained briefly on a
// synthetic trace (q = e) in a temporary folder: its size sets the inference cost, and it
// follows the operator well enough for motion onsets to be measured. The bench stands in for
// the operator: after a human-stream loss (a stalled physics thread on a busy machine) it
// resumes, and counts the losses. Prints one JSON object:
//   {seconds, transport_ms, servo_ms, hidden, human_samples, commands_sent,
//    sample_to_command, inference, studio_added, command_to_response, sample_to_response,
//    goal_studio_added_p99_ms, pass}
// each latency {count, p50_ms, p99_ms, max_ms}. studio_added is sample_to_command less the
// inference of that sample: what the studio itself adds (inbox, thread wake-up, guard) beyond
// the mapping's inference and the configured transport; the goal is p99 <= 2 ms.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/pipelines/teleop/teleop_runner.hpp"
#include "core/episode/episode_header.hpp"
#include "core/learn/mapping_model.hpp"
#include "drivers/sim/sim_rig.hpp"

namespace fs = std::filesystem;
using namespace seedumi;

namespace {

JointVector synthetic(double t_s) {
  const HandLayout layout = HandLayout::wuji();
  JointVector v{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double lo = layout.lower_limits()[j];
    const double hi = layout.upper_limits()[j];
    v[j] = 0.5 * (lo + hi) +
           0.2 * (hi - lo) * std::sin(2.0 * M_PI * 0.4 * t_s + 0.3 * static_cast<double>(j));
  }
  return v;
}

void write_mapping(const fs::path& folder, std::size_t hidden, std::size_t k) {
  std::vector<TimedEncoderReading> trace;
  for (int i = 0; i < 2000; ++i) trace.push_back({i * 0.002, synthetic(i * 0.002)});
  HistoryConfig hc;
  hc.history_length = k;
  const HistoryMatrix h = build_history(trace, hc);
  learn::Matrix x(h.rows, h.cols);
  learn::Matrix y(h.rows, kJointCount);
  for (std::size_t i = 0; i < h.values.size(); ++i) x.data[i] = static_cast<float>(h.values[i]);
  for (std::size_t r = 0; r < h.rows; ++r)
    for (std::size_t j = 0; j < kJointCount; ++j)
      y.at(r, j) = static_cast<float>(trace[r].encoder_rad[j]);
  learn::MlpConfig c;
  c.hidden_sizes = {hidden, hidden};
  c.max_epochs = 40;
  c.seed = 1;
  const learn::MlpRegressor model = learn::MlpRegressor::train(x, y, c);
  learn::ArtifactMetadata m;
  m.joint_order = wuji_joint_names();
  m.history_length_k = k;
  m.input_layout = learn::standard_input_layout(kJointCount, k);
  m.training_episodes = {"synthetic"};
  learn::save_artifact(model, m, folder);
}

nlohmann::json to_json(const LatencySummary& s) {
  return {{"count", s.count}, {"p50_ms", s.p50_ms}, {"p99_ms", s.p99_ms}, {"max_ms", s.max_ms}};
}

int usage() {
  std::cerr << "usage: bench_teleop [SECONDS] [--transport-ms T] [--servo-ms S] [--hidden N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  double transport_ms = 2.0;
  double servo_ms = 3.0;
  std::size_t hidden = 256;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--transport-ms" && has_value)
      transport_ms = std::stod(args[++i]);
    else if (args[i] == "--servo-ms" && has_value)
      servo_ms = std::stod(args[++i]);
    else if (args[i] == "--hidden" && has_value)
      hidden = static_cast<std::size_t>(std::stoul(args[++i]));
    else if (args[i].rfind("--", 0) != 0)
      seconds = std::stod(args[i]);
    else
      return usage();
  }
  if (!(seconds > 0) || hidden < 1) return usage();
  try {
    const fs::path dir = fs::temp_directory_path() / ("bench_teleop-" + std::to_string(getpid()));
    const fs::path folder = dir / "bench-mapping";
    write_mapping(folder, hidden, kDefaultReplayHistoryK);
    auto mapper = learned_teleop_mapper(
        ReplayMapping::load({ReplayMappingKind::Learned, folder}, kDefaultReplayHistoryK));

    SimRigConfig config;
    config.drive = RobotDrive::External;
    config.latency.hand_transport_delay_ms = transport_ms;
    config.latency.servo_delay_ms = servo_ms;
    TeleopTap tap(nullptr, HumanInput::FromRig);
    SimRig rig(config, tap);
    TeleopLoop loop(*mapper, rig.hand(), &rig.arm());
    tap.attach(&loop);
    rig.start();
    TeleopRunner runner(loop);
    runner.start();
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (loop.state() == TeleopState::HumanStreamLost) loop.request_resume();
    }
    runner.stop("bench over");
    rig.stop();
    tap.attach(nullptr);
    fs::remove_all(dir);

    const TeleopStats s = loop.stats();
    constexpr double kGoalMs = 2.0;
    const nlohmann::json out = {{"seconds", seconds},
                                {"transport_ms", transport_ms},
                                {"servo_ms", servo_ms},
                                {"hidden", hidden},
                                {"state", std::string(teleop_state_name(s.state))},
                                {"human_samples", s.human_samples},
                                {"commands_sent", s.commands_sent},
                                {"sample_to_command", to_json(s.sample_to_command)},
                                {"inference", to_json(s.inference)},
                                {"studio_added", to_json(s.studio_added)},
                                {"command_to_response", to_json(s.command_to_response)},
                                {"sample_to_response", to_json(s.sample_to_response)},
                                {"response_onsets", s.response_onsets},
                                {"response_timeouts", s.response_timeouts},
                                {"stream_losses", s.stream_losses},
                                {"resumes", s.resumes},
                                {"late_rig_ticks", rig.stats().late_ticks},
                                {"goal_studio_added_p99_ms", kGoalMs},
                                {"pass", s.studio_added.p99_ms <= kGoalMs}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_teleop: " << e.what() << "\n";
    return 1;
  }
}
