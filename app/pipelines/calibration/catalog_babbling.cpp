// The babble stage: M.1 motor babbling on the sim robot, recorded as a babbling episode.
#include <cmath>
#include <random>

#include "app/pipelines/calibration/catalog_recording.hpp"
#include "app/pipelines/calibration/catalog_stages.hpp"
#include "core/errors.hpp"
#include "drivers/sim/babbling_runner.hpp"

namespace seedumi {

namespace {

// Phase 2: the run in memory written as a babbling episode of a session of its own.
void record_run(const DataRoot& root, Catalog& catalog, const BabbleStageOptions& o,
                const BabblingProtocol& protocol, const std::filesystem::path& protocol_path,
                const BabblingRun& run, const StageControl& control, BabbleStageResult& out) {
  std::mt19937 rng(std::random_device{}());
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng()));
  session.station = "babbling (" + o.rig + ")";
  session.notes = "motor babbling, protocol " + protocol.name;
  catalog.create_session(session);
  out.session_uid = session.uid;

  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, static_cast<std::uint32_t>(rng()));
  record.session_uid = session.uid;
  record.kind = EpisodeKind::Babbling;
  record.notes = "motor babbling (" + protocol.name + ", " + std::to_string(out.duration_s) +
                 " s simulated) through the command guard";
  out.episode_uid = record.uid;
  EpisodeStore store(root);
  {
    CatalogRecording rec(store, catalog, record, std::nullopt, EpisodeWriter::Caller);
    EpisodeHeader header;
    header.episode_uid = record.uid;
    header.session_uid = session.uid;
    header.kind = std::string(episode_kind_name(record.kind));
    header.rig = o.rig;
    header.start_anchor = ClockAnchor::now();
    header.extra = {{"babbling_protocol", protocol.name},
                    {"babbling_protocol_path", std::filesystem::absolute(protocol_path).string()},
                    {"babbling_seed", o.seed ? std::to_string(*o.seed) : std::string("protocol")},
                    {"robot_tick_hz", "1000"}};
    control.report(stage_event(CalibrationStage::Recording, 0, run.samples.size(), "rows"));
    record_babbling_episode(run, rec.staged_dir(), header, header.start_anchor.monotonic_ns,
                            control.cancel.flag());
    const bool whole = !control.cancelled();
    const TimeNs ended_ns =
        record.started_ns + static_cast<TimeNs>(out.duration_s * static_cast<double>(kNsPerSecond));
    std::tie(out.status, out.folder) = rec.finish(whole, ended_ns);
    if (!whole) {
      // Not training data: kept, noted and in the bin, never registered as complete.
      out.cancelled = true;
      catalog.set_notes(record.uid, record.notes + "; cancelled while writing (partial)");
      catalog.discard(record.uid);
    }
  }
  if (!out.cancelled)
    control.report(
        stage_event(CalibrationStage::Recording, run.samples.size(), run.samples.size(), "rows"));
  catalog.end_session(session.uid, realtime_now_ns());
}

}  // namespace

BabbleStageResult babble_to_catalog(const DataRoot& root, Catalog& catalog,
                                    const BabbleStageOptions& o, const StageControl& control) {
  if (o.rig != "sim")
    throw ConfigError("babbling: rig '" + o.rig + "': only the simulated robot ('sim') for now");
  if (o.duration_s && !(*o.duration_s > 0.0)) throw ConfigError("babbling: --seconds must be > 0");
  o.guard.validate();
  const std::filesystem::path protocol_path =
      o.protocol.empty() ? default_babbling_protocol_path() : o.protocol;
  const BabblingProtocol protocol = load_babbling_protocol(protocol_path);
  root.ensure_writable();

  BabblingRunOptions bopt;
  bopt.overrides.duration_s = o.duration_s;
  bopt.overrides.seed = o.seed;
  bopt.guard = o.guard;
  bopt.cancel = control.cancel.flag();
  std::size_t planned = 0;
  bopt.progress = [&](std::size_t done, std::size_t total) {
    planned = total;
    control.report(stage_event(CalibrationStage::Babbling, done, total, "ticks"));
  };
  if (o.live_samples) {
    bopt.latest_sample = [&](const BabblingSample& sample) {
      CalibrationProgress p = stage_event(
          CalibrationStage::Babbling, static_cast<std::size_t>(std::llround(sample.t_s * 1000.0)),
          planned, "ticks");
      p.sample = CalibrationSample{sample.command_rad, sample.encoder_rad};
      control.report(p);
    };
  }
  BabbleStageResult out;
  // Phase 1, in memory: a cancelled or degenerate run (DegenerateRunError) records nothing.
  SimRobotConfig robot_config;
  if (o.robot_exo_seed) robot_config.exo_seed = *o.robot_exo_seed;
  SimRobot robot(robot_config);
  BabblingRun run;
  try {
    run = run_babbling(robot, protocol, bopt);
  } catch (const DegenerateRunError& e) {
    throw DegenerateRunError(std::string(e.what()) +
                             "; nothing was recorded. Babble longer (the default protocol sweeps "
                             "every joint once in ~190 s: leave --seconds out)");
  }
  out.guard = run.guard;
  out.coverage = run.coverage;
  if (run.cancelled || control.cancelled()) {
    out.cancelled = true;
    return out;
  }
  out.samples = run.samples.size();
  out.duration_s = run.samples.empty() ? 0.0 : run.samples.back().t_s;

  record_run(root, catalog, o, protocol, protocol_path, run, control, out);
  return out;
}

}  // namespace seedumi
