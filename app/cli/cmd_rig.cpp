// seedumi rig --rig sim --seconds N [--json] [--config FILE] [--export DIR]
// Runs the simulated rig in real time for N seconds and reports what each
// stream delivered, then the free-space vs contact summary: the live split
// (quasi-static ticks, robot mirroring the operator) and the calibration
// experiments per object (paired replay and command deflection, offline).
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "app/cli/cmd_rig.hpp"
#include "core/errors.hpp"
#include "core/samples/stream_schema.hpp"
#include "drivers/sim/rig_experiments.hpp"
#include "drivers/sim/sim_rig.hpp"

namespace seedumi::cli {
namespace {

struct RigOptions {
  std::string rig = "sim";
  double seconds = 5.0;
  bool json = false;
  std::string config;
  std::string export_dir;
  bool no_calibration = false;
  std::uint64_t seed = 1;
};

// Counts samples and their host-time span per stream; never blocks.
class CountingSink final : public SampleSink {
 public:
  struct Counter {
    std::atomic<std::uint64_t> samples{0};
    std::atomic<TimeNs> first_ns{0};
    std::atomic<TimeNs> last_ns{0};
    void add(TimeNs host_ns) {
      if (samples.fetch_add(1) == 0) first_ns.store(host_ns);
      last_ns.store(host_ns);
    }
    double rate_hz() const {
      const auto n = samples.load();
      const double span = double(last_ns.load() - first_ns.load()) * 1e-9;
      return n > 1 && span > 0 ? double(n - 1) / span : 0.0;
    }
  };
  void on_encoders(EncoderSide side, const EncoderSample& s) override {
    at(stream_of(side)).add(s.t.host_ns);
  }
  void on_command(const JointCommandSample& s) override {
    at(StreamKind::RobotCommands).add(s.t.host_ns);
  }
  void on_joint_state(const JointStateSample& s) override {
    at(StreamKind::RobotJointState).add(s.t.host_ns);
  }
  void on_pose(const PoseSample& s) override { at(StreamKind::WristPose).add(s.t.host_ns); }
  void on_frame(const FrameSample& s) override { at(StreamKind::Fisheye).add(s.t.host_ns); }
  void on_event(const EventSample& s) override { at(StreamKind::Events).add(s.t.host_ns); }
  const Counter& at(StreamKind k) const { return counters_[static_cast<std::size_t>(k)]; }

 private:
  Counter& at(StreamKind k) { return counters_[static_cast<std::size_t>(k)]; }
  std::array<Counter, kStreamKindCount> counters_;
};

nlohmann::json stream_json(const CountingSink& sink) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < kStreamKindCount; ++k) {
    const auto kind = static_cast<StreamKind>(k);
    const auto& c = sink.at(kind);
    const double nominal = schema_for(kind).nominal_rate_hz;
    nlohmann::json j{
        {"samples", c.samples.load()}, {"rate_hz", c.rate_hz()}, {"nominal_hz", nominal}};
    if (kind == StreamKind::Fisheye)
      j["note"] = "rendered by drivers/sim_camera (not part of this rig)";
    out[std::string(stream_name(kind))] = std::move(j);
  }
  return out;
}

nlohmann::json live_json(const SimRigStats& stats) {
  nlohmann::json objects = nlohmann::json::array();
  const auto& d = stats.discrepancy;
  for (const auto& [object, tally] : d.per_object) {
    if (tally.free_ticks + tally.contact_ticks == 0) continue;
    objects.push_back({{"object", object_name(object)},
                       {"free_space_rad", d.free_mean(object)},
                       {"free_space_ticks", tally.free_ticks},
                       {"contact_rad", d.contact_mean(object)},
                       {"contact_ticks", tally.contact_ticks}});
  }
  return objects;
}

nlohmann::json calibration_json(const RigExperiments& e) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : e.rows) {
    const auto& d = r.discrepancy;
    const auto& f = r.deflection;
    rows.push_back({{"object", object_name(d.object)},
                    {"grasp", grasp_type_name(grasp_type_for(d.object))},
                    {"encoder_gap_hold_rad", d.hold_mean_abs_rad},
                    {"encoder_gap_worst_joint_rad", d.hold_max_joint_rad},
                    {"deflection_free_rad", f.free_mean_rad},
                    {"deflection_contact_rad", f.contact_mean_rad},
                    {"contact_torque_nm", f.mean_contact_torque_nm},
                    {"effort_capped_joints", f.effort_capped_joints}});
  }
  nlohmann::json sweep = nlohmann::json::array();
  for (const auto& f : e.load_sweep) {
    sweep.push_back({{"object", object_name(f.object)},
                     {"squeeze", f.squeeze},
                     {"deflection_contact_rad", f.contact_mean_rad},
                     {"effort_capped_joints", f.effort_capped_joints}});
  }
  return {{"per_object", rows}, {"load_sweep", sweep}, {"simulated_s", e.simulated_s}};
}

void print_text(const nlohmann::json& j) {
  std::printf("simulated rig: %.1f s live, real-time factor %.3f, %llu late ticks, status: %s\n",
              j["seconds"].get<double>(), j["real_time_factor"].get<double>(),
              static_cast<unsigned long long>(j["late_ticks"].get<std::uint64_t>()),
              j["status"].get<std::string>().c_str());
  std::printf("\n%-18s %10s %10s %10s\n", "stream", "samples", "rate Hz", "nominal");
  for (const auto& [name, s] : j["streams"].items()) {
    std::printf("%-18s %10llu %10.1f %10.0f\n", name.c_str(),
                static_cast<unsigned long long>(s["samples"].get<std::uint64_t>()),
                s["rate_hz"].get<double>(), s["nominal_hz"].get<double>());
  }
  std::printf("\nlive |e_r - e_h| (rad, quasi-static ticks, robot mirroring the operator)\n");
  std::printf("%-15s %12s %12s\n", "object", "free space", "contact");
  for (const auto& o : j["live"]) {
    std::printf("%-15s %12.4f %12.4f\n", o["object"].get<std::string>().c_str(),
                o["free_space_rad"].get<double>(), o["contact_rad"].get<double>());
  }
  if (!j.contains("calibration")) return;
  std::printf(
      "\ncalibration runs (offline): paired replay gap and command deflection, hold phase, rad\n");
  std::printf("%-15s %-17s %10s %10s %10s %10s %7s\n", "object", "grasp", "gap", "worst jnt",
              "defl free", "defl obj", "capped");
  for (const auto& r : j["calibration"]["per_object"]) {
    std::printf("%-15s %-17s %10.4f %10.4f %10.4f %10.4f %7llu\n",
                r["object"].get<std::string>().c_str(), r["grasp"].get<std::string>().c_str(),
                r["encoder_gap_hold_rad"].get<double>(),
                r["encoder_gap_worst_joint_rad"].get<double>(),
                r["deflection_free_rad"].get<double>(), r["deflection_contact_rad"].get<double>(),
                static_cast<unsigned long long>(r["effort_capped_joints"].get<std::uint64_t>()));
  }
}

int run_rig(const GlobalOptions& global, const RigOptions& o) {
  if (o.rig != "sim")
    throw ConfigError("unknown rig '" + o.rig + "': this command runs the simulated rig ('sim')");
  if (!(o.seconds > 0) || !std::isfinite(o.seconds) || o.seconds > 3600) {
    throw ConfigError("--seconds must be in (0, 3600]");
  }
  SimRigConfig config = o.config.empty() ? SimRigConfig{} : load_sim_rig_config(o.config);
  const std::optional<std::filesystem::path> export_dir =
      o.export_dir.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.export_dir);
  if (export_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*export_dir, ec);
    if (ec)
      throw IoError(export_dir->string() + ": cannot create the export folder: " + ec.message());
  }

  CountingSink sink;
  SimRig rig(config, sink);
  const auto t0 = std::chrono::steady_clock::now();
  rig.start();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  const SimRigStats stats = rig.stats();
  const DeviceStatus status = rig.status();
  rig.stop();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j{{"rig", "sim"},
                   {"scene", config.scene.string()},
                   {"seconds", o.seconds},
                   {"wall_s", wall_s},
                   {"ticks", stats.ticks},
                   {"real_time_factor", stats.real_time_factor},
                   {"late_ticks", stats.late_ticks},
                   {"skipped_ticks", stats.skipped_ticks},
                   {"instabilities", stats.instabilities},
                   {"status", status.text},
                   {"streams", stream_json(sink)},
                   {"live", live_json(stats)}};
  if (!o.no_calibration || export_dir) {
    const auto c0 = std::chrono::steady_clock::now();
    const RigExperiments experiments = run_rig_experiments(config, o.seed, export_dir);
    const double c_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    j["calibration"] = calibration_json(experiments);
    j["calibration"]["wall_s"] = c_wall;
    j["calibration"]["faster_than_real_time"] = c_wall > 0 ? experiments.simulated_s / c_wall : 0.0;
  }
  if (export_dir) j["export_dir"] = export_dir->string();
  if (global.json || o.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    print_text(j);
  }
  return status.level == StatusLevel::Error ? 2 : 0;
}

}  // namespace

void add_rig_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<RigOptions>();
  auto* cmd = app.add_subcommand(
      "rig", "run the simulated rig: stream rates and the free-space vs contact summary");
  cmd->add_option("--rig", opts->rig, "which rig (sim)");
  cmd->add_option("--seconds", opts->seconds, "how long to run the live rig, in seconds");
  cmd->add_flag("--json", opts->json, "machine-readable output");
  cmd->add_option("--config", opts->config,
                  "rig config (JSON; see drivers/sim/sim_rig_config.hpp)");
  cmd->add_option("--export", opts->export_dir,
                  "write the calibration traces and summaries as CSV here");
  cmd->add_flag("--no-calibration", opts->no_calibration, "skip the offline calibration runs");
  cmd->add_option("--seed", opts->seed, "seed of the calibration runs");
  cmd->callback(
      [opts, &run] { run = [opts](const GlobalOptions& g) { return run_rig(g, *opts); }; });
}

}  // namespace seedumi::cli
