#include "app/pipelines/calibration/paired_replay_catalog.hpp"

#include "app/pipelines/calibration/catalog_recording.hpp"
#include "app/pipelines/calibration/paired_dataset.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"
#include "drivers/sim/sim_objects.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi {
namespace {

constexpr TimeNs kTickNs = kNsPerMs;  // the robot's 1 kHz control tick

// The catalog refuses such a mapping uid at link time; refuse it before anything is recorded.
void check_mapping_uid(const std::string& uid, const std::filesystem::path& path) {
  bool ok = !uid.empty() && uid.size() <= 128 && uid.front() != '.';
  for (const char c : uid)
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                c == '-' || c == '_' || c == '.');
  if (!ok)
    throw ConfigError("mapping " + path.string() + ": its name '" + uid +
                      "' is used as the catalog's mapping uid and may hold only letters, digits, "
                      "'-', '_' and '.'; rename it");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ReplayMapping

struct ReplayMapping::Impl {
  ReplayMappingSource source;
  std::string uid;
  std::size_t k = 0;
  std::optional<learn::MappingModel> model;
  std::optional<PolynomialBaseline> polynomial;
  std::optional<ExoskeletonUnit> robot_unit;  // RobotUnitInverse
  HistoryBuilder history;
  std::vector<float> x;
  std::vector<float> y;
  JointVector last_valid_rad{};  // polynomial: hold a missing joint's last reading
  bool has_valid = false;
};

std::string replay_mapping_kind_name(ReplayMappingKind kind) {
  switch (kind) {
    case ReplayMappingKind::Learned:
      return "learned";
    case ReplayMappingKind::Polynomial:
      return "polynomial";
    case ReplayMappingKind::RobotUnitInverse:
      return "robot_unit_inverse";
  }
  return "unknown";
}

ReplayMapping::ReplayMapping(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplayMapping::ReplayMapping(ReplayMapping&&) noexcept = default;
ReplayMapping& ReplayMapping::operator=(ReplayMapping&&) noexcept = default;
ReplayMapping::~ReplayMapping() = default;

ReplayMapping ReplayMapping::load(const ReplayMappingSource& source, std::size_t k,
                                  const std::string& uid) {
  HistoryConfig hc;
  hc.history_length = k;
  hc.validate();
  auto impl = std::make_unique<Impl>();
  impl->source = source;
  impl->k = k;
  if (source.kind == ReplayMappingKind::Learned) {
    // A trailing '/' would make the folder name empty.
    const std::filesystem::path folder = source.path.lexically_normal();
    impl->uid = !uid.empty()
                    ? uid
                    : (folder.has_filename() ? folder : folder.parent_path()).filename().string();
    check_mapping_uid(impl->uid, source.path);
    learn::MappingModel model = learn::MappingModel::load(source.path, {wuji_joint_names(), k});
    // The features the model was trained on, as its stored layout names them (one builder for
    // training, replay, teleop and export).
    hc.memory = learn::history_memory_of_layout(model.metadata().input_layout, kJointCount, k,
                                                (source.path / learn::kMetadataFileName).string());
    const std::size_t want = HistoryFeatures::feature_count(k, hc.memory);
    if (model.input_size() != want || model.output_size() != kJointCount)
      throw ConfigError("mapping model: " + (source.path / learn::kMetadataFileName).string() +
                        " takes " + std::to_string(model.input_size()) + " inputs and gives " +
                        std::to_string(model.output_size()) +
                        " commands, but paired replay feeds the history features e_t ⊕ h_t (" +
                        std::to_string(want) + " inputs for K=" + std::to_string(k) + ", memory " +
                        history_memory_name(hc.memory) +
                        ") and drives 20 joints; retrain it on build_history features");
    impl->x.assign(model.input_size(), 0.0f);
    impl->y.assign(model.output_size(), 0.0f);
    impl->model.emplace(std::move(model));
  } else if (source.kind == ReplayMappingKind::Polynomial) {
    impl->uid = !uid.empty() ? uid : source.path.stem().string();
    check_mapping_uid(impl->uid, source.path);
    impl->polynomial = PolynomialBaseline::load(source.path);
  } else {
    impl->uid = !uid.empty() ? uid : replay_mapping_kind_name(source.kind);
    check_mapping_uid(impl->uid, source.path);
    impl->robot_unit.emplace(source.robot_exo_seed.value_or(SimRobotConfig{}.exo_seed));
  }
  impl->history = HistoryBuilder(hc);
  for (const double v : source.command_offset_rad)
    if (!std::isfinite(v))
      throw ConfigError("mapping '" + impl->uid + "': a command offset is not finite");
  return ReplayMapping(std::move(impl));
}

const std::string& ReplayMapping::uid() const {
  return impl_->uid;
}
const ReplayMappingSource& ReplayMapping::source() const {
  return impl_->source;
}
std::size_t ReplayMapping::history_length_k() const {
  return impl_->k;
}
HistoryMemory ReplayMapping::history_memory() const {
  return impl_->history.config().memory;
}

void ReplayMapping::reset() {
  impl_->history.reset();
  impl_->has_valid = false;
}

std::optional<JointVector> ReplayMapping::command(const TimedEncoderReading& reading) {
  std::optional<JointVector> q = raw_command(reading);
  if (q)
    for (std::size_t j = 0; j < kJointCount; ++j) (*q)[j] += impl_->source.command_offset_rad[j];
  return q;
}

std::optional<JointVector> ReplayMapping::raw_command(const TimedEncoderReading& reading) {
  Impl& s = *impl_;
  if (s.polynomial || s.robot_unit) {
    JointVector e = reading.encoder_rad;
    bool complete = true;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (std::isfinite(e[j])) {
        s.last_valid_rad[j] = e[j];
      } else if (s.has_valid) {
        e[j] = s.last_valid_rad[j];
      } else {
        complete = false;
      }
    }
    if (!complete) return std::nullopt;
    s.has_valid = true;
    return s.polynomial ? s.polynomial->predict(e) : s.robot_unit->static_inverse(e);
  }
  const HistoryFeatures& f = s.history.push(reading);
  for (std::size_t i = 0; i < s.x.size(); ++i) s.x[i] = static_cast<float>(f.values[i]);
  if (s.model->infer(s.x.data(), s.y.data()) != learn::InferStatus::Ok) return std::nullopt;
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] = static_cast<double>(s.y[j]);
  return q;
}

// ---------------------------------------------------------------------------------------------
// The batch

std::vector<std::string> PairedReplayBatch::complete_replay_uids() const {
  std::vector<std::string> out;
  for (const auto& r : replays)
    if (r.end == ReplayEnd::Complete) out.push_back(r.replay_uid);
  return out;
}

std::optional<ReplayMappingSource> find_replay_mapping(
    const DataRoot& root, const Catalog& catalog, const std::string& rig,
    const std::optional<ReplayMappingSource>& explicit_source) {
  if (explicit_source) return explicit_source;
  if (const auto active = catalog.active_mapping(rig))
    return ReplayMappingSource{ReplayMappingKind::Learned, root.path() / active->relative_path};
  const std::filesystem::path dir = root.path() / "mappings";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  std::optional<ReplayMappingSource> newest;
  std::filesystem::file_time_type newest_time{};
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto meta = entry.path() / learn::kMetadataFileName;
    if (!std::filesystem::is_regular_file(meta, ec)) continue;
    const auto t = std::filesystem::last_write_time(meta, ec);
    if (ec) continue;
    if (!newest || t > newest_time) {
      newest = ReplayMappingSource{ReplayMappingKind::Learned, entry.path()};
      newest_time = t;
    }
  }
  return newest;
}

void check_replay_sources(const Catalog& catalog, const std::vector<std::string>& human_uids) {
  if (human_uids.empty()) throw ConfigError("paired replay: no human episodes given");
  for (std::size_t i = 0; i < human_uids.size(); ++i) {
    const std::string& uid = human_uids[i];
    for (std::size_t j = 0; j < i; ++j)
      if (human_uids[j] == uid)
        throw ConfigError("paired replay: episode '" + uid + "' is listed twice");
    const std::optional<EpisodeRecord> e = catalog.get_episode(uid);
    if (!e) throw ConfigError("paired replay: no episode '" + uid + "' in the catalog");
    if (e->kind != EpisodeKind::HumanDemo)
      throw ConfigError("paired replay: episode '" + uid + "' is a " +
                        std::string(episode_kind_name(e->kind)) +
                        " episode; only human_demo episodes can be replayed");
    if (e->status != EpisodeStatus::Complete && e->status != EpisodeStatus::Recovered)
      throw ConfigError(
          "paired replay: episode '" + uid + "' is " + std::string(episode_status_name(e->status)) +
          "; only finished (complete or recovered) episodes can be replayed" +
          (e->status == EpisodeStatus::Discarded ? " (restore it from the bin)" : ""));
    if (e->relative_path.empty())
      throw ConfigError("paired replay: episode '" + uid + "' has no files on disk");
  }
}

namespace {

SimObject sim_object_of(const std::string& catalog_object) {
  const std::optional<SimObject> o = object_from_name(catalog_object);
  return o ? *o : SimObject::FreeSpace;  // an object the sim has no model of: free space
}

struct EpisodeContext {
  const EpisodeRecord* source = nullptr;
  std::string session_uid;
  std::uint32_t uid_random = 0;
};

bool cancelled(const PairedReplayOptions& o) {
  return o.cancel.cancelled();
}

double seconds(TimeNs t_ns) {
  return static_cast<double>(t_ns) * 1e-9;
}

// Phase 1: the first command, from the first reading that gives one (the robot starts there).
// Returns the index of the next unread sample.
std::size_t prime_mapping(ReplayMapping& mapping, const TimedJointStream& human,
                          const std::string& uid, std::optional<JointVector>& command) {
  mapping.reset();
  std::size_t next = 0;
  while (next < human.t_rel_ns.size() && !command) {
    command = mapping.command({seconds(human.t_rel_ns[next]), human.value_rad[next]});
    ++next;
  }
  if (!command)
    throw FormatError("paired replay: episode '" + uid +
                      "': the mapping gives no command for any human_encoders sample (all "
                      "missing or non-finite)");
  return next;
}

// Phase 2: the robot at the first command, and the guard armed from what it measures.
JointStateSample arm_robot(SimRobot& robot, SimObject object, const JointVector& command,
                           CommandGuard& guard) {
  robot.set_object(object, command);
  JointStateSample measured;
  measured.position_rad = robot.hand().positions();
  measured.effort_nm = robot.hand().efforts();
  const ArmResult armed = guard.arm(measured);
  if (armed != ArmResult::Armed)
    throw Error("paired replay: the command guard refused to arm (" +
                std::string(arm_result_name(armed)) + "): " + guard.last_fault_reason());
  return measured;
}

// Phase 3: the replay's catalog row and episode header, linked to its source.
std::pair<EpisodeRecord, EpisodeHeader> replay_record(const EpisodeContext& ctx,
                                                      const TimedJointStream& human,
                                                      const ReplayMapping& mapping,
                                                      SimObject object,
                                                      const PairedReplayOptions& o) {
  const EpisodeRecord& src = *ctx.source;
  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, ctx.uid_random);
  record.session_uid = ctx.session_uid;
  record.kind = EpisodeKind::RobotReplay;
  record.task = src.task;
  record.object = src.object;
  record.operator_name = src.operator_name;
  record.mapping_uid = mapping.uid();
  record.notes = "paired replay of " + src.uid + " through " + mapping.uid();
  EpisodeHeader header;
  header.episode_uid = record.uid;
  header.session_uid = record.session_uid;
  header.kind = std::string(episode_kind_name(record.kind));
  header.task = record.task;
  header.object = record.object;
  header.operator_name = record.operator_name;
  header.rig = o.rig;
  header.mapping_uid = record.mapping_uid;
  header.start_anchor = ClockAnchor::now();
  header.extra = {
      {"source_episode_uid", src.uid},
      {"source_time_origin_host_ns", std::to_string(human.origin_host_ns)},
      {"replay_origin_host_ns", std::to_string(header.start_anchor.monotonic_ns)},
      {"mapping_kind", replay_mapping_kind_name(mapping.source().kind)},
      {"mapping_path", mapping.source().path.empty()
                           ? std::string()
                           : std::filesystem::absolute(mapping.source().path).string()},
      {"history_length_k", std::to_string(mapping.history_length_k())},
      {"robot_tick_hz", std::to_string(kNsPerSecond / kTickNs)},
      {"sim_object", std::string(object_name(object))},
  };
  return {std::move(record), std::move(header)};
}

// One tick's streams: the command applied at t, what the robot measured one tick later.
void record_tick(CatalogRecording& rec, TimeNs t_ns, TimeNs origin_ns, const JointVector& applied,
                 const RobotStep& step, std::uint32_t seq) {
  rec.wait_for_room(StreamKind::RobotEncoders);
  rec.wait_for_room(StreamKind::RobotCommands);
  rec.wait_for_room(StreamKind::RobotJointState);
  JointCommandSample c;
  c.t = {t_ns, origin_ns + t_ns};
  c.position_rad = applied;
  rec.recorder().on_command(c);
  const Timestamp measured_t{t_ns + kTickNs, origin_ns + t_ns + kTickNs};
  EncoderSample e;
  e.t = measured_t;
  e.seq = seq;
  e.angle_rad = step.encoder_rad;
  rec.recorder().on_encoders(EncoderSide::Robot, e);
  JointStateSample j;
  j.t = measured_t;
  j.position_rad = step.position_rad;
  j.effort_nm = step.effort_nm;
  rec.recorder().on_joint_state(j);
}

// What the tick loop needs and keeps between ticks.
struct TickLoop {
  const TimedJointStream& human;
  ReplayMapping& mapping;
  SimRobot& robot;
  CommandGuard& guard;
  CatalogRecording& rec;
  TimeNs origin_ns = 0;
  std::size_t next = 0;  // the next human sample to feed the mapping
  JointVector command{};
  JointStateSample measured;
};

// Phase 4: the robot's 1 kHz ticks until the source ends, a cancel, the recorder failing or the
// guard stopping. Returns why it stopped early (empty when the whole source was replayed).
std::string run_ticks(TickLoop& loop, const PairedReplayOptions& o, ReplayedEpisode& out,
                      const std::function<void(double)>& episode_progress) {
  const std::size_t ticks = static_cast<std::size_t>(loop.human.t_rel_ns.back() / kTickNs) + 1;
  std::uint32_t seq = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    if (cancelled(o)) {
      out.end = ReplayEnd::Cancelled;
      return "cancelled";
    }
    if (loop.rec.recorder().failed()) {
      out.end = ReplayEnd::Failed;
      return "recorder failed: " + loop.rec.recorder().failure();
    }
    const TimeNs t_ns = static_cast<TimeNs>(k) * kTickNs;
    // Every human sample up to this tick: the latest command wins (hold between samples).
    while (loop.next < loop.human.t_rel_ns.size() && loop.human.t_rel_ns[loop.next] <= t_ns) {
      const auto q = loop.mapping.command(
          {seconds(loop.human.t_rel_ns[loop.next]), loop.human.value_rad[loop.next]});
      if (q) loop.command = *q;
      ++loop.next;
      ++out.human_samples;
    }
    // Guard time runs one tick ahead so its first tick follows arm() strictly.
    const TimeNs guard_ns = t_ns + kTickNs;
    loop.guard.submit(loop.command, guard_ns);
    const GuardOutput g = loop.guard.tick(guard_ns, loop.measured);
    if (g.action == GuardAction::DisableHand || g.state == GuardState::Faulted ||
        g.state == GuardState::EStopped) {
      out.end = ReplayEnd::Failed;
      return "the command guard stopped the replay at t = " + std::to_string(seconds(t_ns)) +
             " s: " + format_guard_status(loop.guard.status());
    }
    const JointVector applied = g.send() ? g.command_rad : loop.guard.last_output_rad();
    const RobotStep& step = loop.robot.step(applied);
    loop.measured.t.host_ns = guard_ns;
    loop.measured.position_rad = step.position_rad;
    loop.measured.effort_nm = step.effort_nm;
    record_tick(loop.rec, t_ns, loop.origin_ns, applied, step, seq++);
    ++out.ticks;
    if (episode_progress && o.progress_every_ticks > 0 && out.ticks % o.progress_every_ticks == 0)
      episode_progress(static_cast<double>(out.ticks) / static_cast<double>(ticks));
  }
  return {};
}

ReplayedEpisode replay_one(EpisodeStore& store, Catalog& catalog, const TimedJointStream& human,
                           const EpisodeContext& ctx, ReplayMapping& mapping, SimRobot& robot,
                           const PairedReplayOptions& o,
                           const std::function<void(double)>& episode_progress) {
  const EpisodeRecord& src = *ctx.source;
  ReplayedEpisode out;
  out.human_uid = src.uid;
  std::optional<JointVector> first;
  const std::size_t next = prime_mapping(mapping, human, src.uid, first);
  const SimObject object = sim_object_of(src.object);
  CommandGuard guard(o.guard);
  const JointStateSample measured = arm_robot(robot, object, *first, guard);
  auto [record, header] = replay_record(ctx, human, mapping, object, o);
  const TimeNs origin_ns = header.start_anchor.monotonic_ns;
  CatalogRecording rec(store, catalog, record, std::move(header), EpisodeWriter::OwnRecorder,
                       src.uid);
  out.replay_uid = rec.uid();
  out.human_samples = next;

  TickLoop loop{human, mapping, robot, guard, rec, origin_ns, next, *first, measured};
  const std::string stop_reason = run_ticks(loop, o, out, episode_progress);

  // Phase 5: settle the row. From the finish on a failure must not lose it: link it first.
  out.guard = guard.status();
  out.duration_s = seconds(static_cast<TimeNs>(out.ticks) * kTickNs);
  const bool whole = out.end == ReplayEnd::Complete;
  const TimeNs ended_ns = record.started_ns + static_cast<TimeNs>(out.ticks) * kTickNs;
  std::tie(out.status, out.folder) = rec.finish(whole, ended_ns);
  catalog.link_replay(src.uid, out.replay_uid, mapping.uid());
  // A mapping of the catalog's table: record it through the API that checks it exists (the row
  // already names it; this keeps the two in step when the table is the source of truth).
  if (catalog.get_mapping(mapping.uid()))
    catalog.set_episode_mapping(out.replay_uid, mapping.uid());
  if (!whole) {
    out.note = "partial replay (" + stop_reason + " after " + std::to_string(out.duration_s) +
               " s of " + std::to_string(seconds(human.t_rel_ns.back() + kTickNs)) + " s)";
    catalog.set_notes(out.replay_uid, record.notes + "; " + out.note);
    // Not paired-training data: in the bin, restorable, linked to its source.
    catalog.discard(out.replay_uid);
  }
  return out;
}

}  // namespace

PairedReplayBatch replay_human_episodes(const DataRoot& root, Catalog& catalog,
                                        const std::vector<std::string>& human_uids,
                                        ReplayMapping& mapping, const PairedReplayOptions& o) {
  if (o.rig != "sim")
    throw ConfigError("paired replay: rig '" + o.rig +
                      "': only the simulated robot ('sim') "
                      "can replay for now");
  o.guard.validate();
  check_replay_sources(catalog, human_uids);
  if (mapping.history_length_k() != o.history_length_k)
    throw ConfigError("paired replay: the mapping was loaded for K=" +
                      std::to_string(mapping.history_length_k()) +
                      " but the rig builds K=" + std::to_string(o.history_length_k));
  root.ensure_writable();
  EpisodeStore store(root);
  std::mt19937 rng(std::random_device{}());

  PairedReplayBatch batch;
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng()));
  session.station = o.station + " (" + o.rig + ")";
  session.notes = "paired replay through " + mapping.uid();
  catalog.create_session(session);
  batch.session_uid = session.uid;

  const std::size_t total = human_uids.size();
  std::size_t done = 0;
  const auto report = [&](double episode_fraction, const std::string& current,
                          const std::string& replay_uid) {
    if (!o.progress) return;
    PairedReplayProgress p;
    p.episodes_done = done;
    p.episodes_total = total;
    p.fraction = (static_cast<double>(done) + episode_fraction) / static_cast<double>(total);
    p.human_uid = current;
    p.replay_uid = replay_uid;
    o.progress(p);
  };

  try {
    SimRobotConfig robot_config;
    if (o.robot_exo_seed) robot_config.exo_seed = *o.robot_exo_seed;
    SimRobot robot(robot_config);
    for (std::size_t i = 0; i < total; ++i) {
      if (cancelled(o)) {
        batch.cancelled = true;
        break;
      }
      const std::string& uid = human_uids[i];
      report(0.0, uid, "");
      const EpisodeRecord source = *catalog.get_episode(uid);
      EpisodeContext ctx;
      ctx.source = &source;
      ctx.session_uid = session.uid;
      ctx.uid_random = static_cast<std::uint32_t>(rng());
      try {
        const TimedJointStream human = read_encoder_stream(
            root.path() / source.relative_path / kEpisodeFile, "human_encoders");
        ReplayedEpisode r = replay_one(store, catalog, human, ctx, mapping, robot, o,
                                       [&](double f) { report(f, uid, ""); });
        const ReplayEnd end = r.end;
        const std::string note = r.note;
        const std::string replay_uid = r.replay_uid;
        batch.replays.push_back(std::move(r));
        if (end == ReplayEnd::Cancelled) {
          batch.cancelled = true;
          break;
        }
        if (end == ReplayEnd::Failed) {
          batch.error = "episode '" + uid + "': " + note;
          break;
        }
        ++done;
        report(0.0, i + 1 < total ? human_uids[i + 1] : "", replay_uid);
      } catch (const std::exception& e) {
        batch.error = "episode '" + uid + "': " + e.what();
        break;
      }
    }
  } catch (const std::exception& e) {  // the robot could not be built
    batch.error = e.what();
  }
  try {
    catalog.end_session(session.uid, realtime_now_ns());
  } catch (const std::exception& e) {
    if (batch.error.empty()) batch.error = std::string("ending the session: ") + e.what();
  }
  return batch;
}

}  // namespace seedumi
