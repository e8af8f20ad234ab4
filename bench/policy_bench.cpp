// bench_policy: the per-step cost of talking to an openpi policy server, beyond
// the server's own inference time: build the observation (800x800 fisheye ->
// 224x224 RGB + e_t, ObservationBuilder), pack it, send it, wait for the reply,
// decode the chunk. Against the local Python server
// (tests/drivers/policy/fake_policy_server.py, inference time ~0), on loopback.
//
//   bench_policy [--steps N] [--size PX] [--horizon H]   -> JSON on stdout
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/export/sample_contract.hpp"
#include "core/policy/policy_executor.hpp"
#include "drivers/policy/openpi_policy.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

nlohmann::json summary(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto q = [&v](double p) {
    return v[std::min(v.size() - 1,
                      static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1)];
  };
  double sum = 0;
  for (double x : v) sum += x;
  return {{"p50_ms", q(0.50)},
          {"p99_ms", q(0.99)},
          {"max_ms", v.back()},
          {"mean_ms", sum / static_cast<double>(v.size())}};
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 300;
  int size = 224;
  int horizon = 16;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--steps")
      steps = std::stoi(argv[i + 1]);
    else if (a == "--size")
      size = std::stoi(argv[i + 1]);
    else if (a == "--horizon")
      horizon = std::stoi(argv[i + 1]);
    else {
      std::cerr << "bench_policy: unknown option " << a << "\n";
      return 2;
    }
  }
  // The local server.
  int out[2];
  if (pipe(out) != 0) return 1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  std::string py = "/usr/bin/python3";
  std::string script =
      std::string(SEEDUMI_SOURCE_DIR) + "/tests/drivers/policy/fake_policy_server.py";
  std::string h = "--horizon", hv = std::to_string(horizon);
  char* args[] = {py.data(), script.data(), h.data(), hv.data(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], &fa, nullptr, args, environ) != 0) {
    std::cerr << "bench_policy: cannot start " << script << "\n";
    return 1;
  }
  close(out[1]);
  FILE* f = fdopen(out[0], "r");
  char line[64] = {};
  if (!fgets(line, sizeof line, f) || std::strncmp(line, "PORT ", 5) != 0) {
    std::cerr << "bench_policy: the server did not start\n";
    return 1;
  }
  const std::string uri = "ws://127.0.0.1:" + std::string(line + 5, std::strcspn(line + 5, "\n"));

  nlohmann::json report;
  {
    seedumi::OpenpiConfig config;
    config.uri = uri;
    seedumi::OpenpiPolicy policy(config);
    seedumi::SampleOptions options;
    options.image_width = size;
    options.image_height = size;
    seedumi::ObservationBuilder builder(options);
    std::vector<std::uint8_t> frame(800 * 800 * 3);
    for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<std::uint8_t>(i * 7);
    seedumi::ObservationInputs in;
    in.frame = {frame.data(), 800, 800, 0, seedumi::PixelOrder::Bgr};
    seedumi::PolicyObservation obs;
    std::vector<double> build_ms, round_trip_ms, server_ms, overhead_ms, pack_ms;
    for (int k = -20; k < steps; ++k) {  // 20 warm-up steps
      in.encoders_rad.fill(0.001 * k);
      const auto t0 = Clock::now();
      builder.build(in, obs.sample);
      const double b = ms_since(t0);
      obs.step = k;
      const auto t1 = Clock::now();
      const std::string packed = policy.pack_observation(obs);
      const double p = ms_since(t1);
      const seedumi::openpi::Message m = policy.call(packed);
      const auto* actions = m.array("actions");
      const std::vector<double> values = actions->to_doubles();
      const double rt = ms_since(t1);
      const double infer = m.fields["server_timing"]["infer_ms"].get<double>();
      if (k < 0 || values.empty()) continue;
      build_ms.push_back(b);
      pack_ms.push_back(p);
      round_trip_ms.push_back(rt);
      server_ms.push_back(infer);
      overhead_ms.push_back(b + rt - infer);
    }
    // The control loop while inference runs: a 1 kHz loop (sleep_until each 1 ms deadline)
    // calls command_at() every tick and observe() every policy step, against a server that
    // takes 30 ms per chunk ("slow:30"). Lateness = when the tick's work finished - its deadline.
    std::vector<double> late_ms, call_ms;
    std::size_t holding = 0;
    std::size_t chunks = 0;
    {
      seedumi::PolicyExecutor executor(
          policy, {{seedumi::ChunkExecution::TemporalEnsemble, 0.01, 1}, options.fps});
      const int ticks = 3000;
      const auto start = Clock::now();
      std::int64_t next_k = 0;
      for (int t = 0; t < ticks; ++t) {
        const auto due = start + std::chrono::milliseconds(t);
        std::this_thread::sleep_until(due);
        const auto c0 = Clock::now();
        const seedumi::TimeNs t_ns = static_cast<seedumi::TimeNs>(t) * seedumi::kNsPerMs;
        if (static_cast<double>(t) >= static_cast<double>(next_k) * 1000.0 / options.fps) {
          seedumi::PolicyObservation o = obs;
          o.step = next_k++;
          o.prompt = "slow:30";
          executor.observe(std::move(o), t_ns);
        }
        const seedumi::ExecutorCommand c = executor.command_at(t_ns);
        if (c.state == seedumi::ExecutorState::Holding) ++holding;
        call_ms.push_back(ms_since(c0));
        late_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - due).count());
      }
      chunks = executor.take_records().size();
    }
    report = {{"benchmark", "policy_client"},
              {"control_loop_1khz_while_inferring",
               {{"server_infer_ms", 30},
                {"ticks", late_ms.size()},
                {"chunks", chunks},
                {"holding_ticks", holding},
                {"tick_lateness", summary(late_ms)},
                {"control_thread_work", summary(call_ms)}}},
              {"steps", steps},
              {"image", std::to_string(size) + "x" + std::to_string(size)},
              {"horizon", horizon},
              {"request_bytes", policy.pack_observation(obs).size()},
              {"observation_build", summary(build_ms)},
              {"client_pack", summary(pack_ms)},
              {"round_trip_incl_decode", summary(round_trip_ms)},
              {"server_infer", summary(server_ms)},
              {"overhead_beyond_server_infer", summary(overhead_ms)}};
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::cout << report.dump(2) << "\n";
  return 0;
}
