// Grasps of the simulated operator recorded as human_demo episodes (the one-shot pipeline's
// demonstrations, in the catalog like any recorded demo).
#include <cmath>
#include <optional>
#include <random>
#include <tuple>

#include "app/pipelines/calibration/catalog_recording.hpp"
#include "app/pipelines/calibration/catalog_stages.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"
#include "drivers/sim/grasp_intent.hpp"
#include "drivers/sim/object_catalog.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_objects.hpp"

namespace seedumi {
namespace {

SimObject require_object(const std::string& name) {
  const std::optional<SimObject> object = object_from_name(name);
  if (!object || *object == SimObject::FreeSpace) {
    std::string known;
    for (const SimObject c : kCalibrationObjects) known += " " + std::string(object_name(c));
    throw ConfigError("demonstrations: '" + name + "' is not a calibration object; choose from" +
                      known);
  }
  return *object;
}

// The operator's contact as the sim knows it, as "start-end" ms intervals (end exclusive) on the
// episode's clock (0 at its first sample): the recordings carry no contact ground truth
// otherwise, and scoring counts a row as contact when either hand touches the object.
std::string contact_intervals_ms(const HumanTrace& trace) {
  std::string out;
  const double t0 = trace.samples.front().t_s;
  std::optional<long long> start;
  auto ms = [t0](double t_s) { return std::llround((t_s - t0) * 1000.0); };
  for (const HumanSample& s : trace.samples) {
    const bool touching = s.contact.any();
    if (touching && !start) start = ms(s.t_s);
    if (!touching && start) {
      out += (out.empty() ? "" : ",") + std::to_string(*start) + "-" + std::to_string(ms(s.t_s));
      start.reset();
    }
  }
  if (start)
    out += (out.empty() ? "" : ",") + std::to_string(*start) + "-" +
           std::to_string(ms(trace.samples.back().t_s) + 1);
  return out;
}

// One grasp's 1 kHz exoskeleton encoders into a staged human_demo episode, then committed.
std::string record_one(EpisodeStore& store, Catalog& catalog, const SimDemoRequest& request,
                       const HumanTrace& trace, const std::string& session_uid,
                       const std::string& rig, std::uint32_t random, std::uint64_t human_exo_seed) {
  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, random);
  record.session_uid = session_uid;
  record.kind = EpisodeKind::HumanDemo;
  record.object = request.object;
  record.notes = "sim operator grasp of " + request.object + ", seed " +
                 std::to_string(request.seed) +
                 (request.role.empty() ? std::string() : " (" + request.role + ")");
  EpisodeHeader header;
  header.episode_uid = record.uid;
  header.session_uid = session_uid;
  header.kind = std::string(episode_kind_name(record.kind));
  header.object = record.object;
  header.rig = rig;
  header.start_anchor = ClockAnchor::now();
  header.extra = {{"sim_grasp_seed", std::to_string(request.seed)},
                  {"sim_object", request.object},
                  {"calibration_role", request.role},
                  {"sim_human_exo_seed", std::to_string(human_exo_seed)},
                  {std::string(kOperatorContactExtra), contact_intervals_ms(trace)}};
  const TimeNs origin_ns = header.start_anchor.monotonic_ns;
  CatalogRecording rec(store, catalog, record, std::move(header), EpisodeWriter::OwnRecorder);
  std::uint32_t seq = 0;
  for (const HumanSample& s : trace.samples) {
    rec.wait_for_room(StreamKind::HumanEncoders);
    EncoderSample e;
    e.t.device_ns = static_cast<TimeNs>(std::llround(s.t_s * 1e9));
    e.t.host_ns = origin_ns + e.t.device_ns;
    e.seq = seq++;
    e.angle_rad = s.encoder_rad;
    rec.recorder().on_encoders(EncoderSide::Human, e);
  }
  const TimeNs length_ns = static_cast<TimeNs>(std::llround(trace.samples.back().t_s * 1e9));
  const auto [status, folder] = rec.finish(true, record.started_ns + length_ns);
  if (status != EpisodeStatus::Complete)
    throw IoError("demonstration " + record.uid + " could not be written completely (" +
                  std::string(episode_status_name(status)) + "); it is in " + folder.string());
  return record.uid;
}

// The catalog seeds the five calibration objects; an object a lab added as a data file
// (resources/sim/objects/) is registered from its file before its first demo is filed.
void ensure_catalog_object(Catalog& catalog, const SimObject& object) {
  const std::string name(object_name(object));
  for (const ObjectRecord& known : catalog.objects())
    if (known.name == name) return;
  const ObjectCatalog objects = default_object_catalog();
  const ObjectSpec& spec = objects.at(object);
  ObjectRecord record;
  record.name = name;
  record.title = name;
  record.shape = std::string(object_shape_name(spec.shape));
  std::string size;
  for (const double half_m : spec.size_m)
    size += (size.empty() ? "" : " x ") + std::to_string(int(std::lround(2000.0 * half_m))) + " mm";
  record.size = size;
  record.grasp_type = spec.grasps.empty() ? "" : std::string(grasp_type_name(spec.grasps[0].type));
  record.description = "sim object from " + spec.file.filename().string() +
                       (spec.calibration ? "" : " (in no calibration set)");
  catalog.add_object(record);
}

}  // namespace

SimDemoBatch record_sim_demos(const DataRoot& root, Catalog& catalog,
                              const std::vector<SimDemoRequest>& requests, const std::string& rig,
                              const StageControl& control,
                              std::optional<std::uint64_t> human_exo_seed) {
  if (rig != "sim")
    throw ConfigError("demonstrations: rig '" + rig + "': only the simulated operator ('sim')");
  std::vector<SimObject> objects;
  for (const SimDemoRequest& r : requests) objects.push_back(require_object(r.object));
  root.ensure_writable();
  for (const SimObject& object : objects) ensure_catalog_object(catalog, object);
  EpisodeStore store(root);
  std::mt19937 rng(std::random_device{}());
  SimDemoBatch batch;
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng()));
  session.station = "sim demonstrations (" + rig + ")";
  session.notes = "calibration grasps of the simulated operator";
  catalog.create_session(session);
  batch.session_uid = session.uid;
  SimHumanConfig human_config;
  if (human_exo_seed) human_config.exo_seed = *human_exo_seed;
  SimHuman human(human_config);
  try {
    for (std::size_t i = 0; i < requests.size(); ++i) {
      // Between grasps only: each episode is recorded whole or not at all.
      if (control.cancelled()) {
        batch.cancelled = true;
        break;
      }
      const HumanTrace trace = human.run(default_intent(objects[i]), objects[i], requests[i].seed);
      if (trace.samples.empty())
        throw ConfigError("sim human produced an empty grasp for " + requests[i].object);
      batch.episode_uids.push_back(record_one(store, catalog, requests[i], trace, session.uid, rig,
                                              static_cast<std::uint32_t>(rng()),
                                              human_config.exo_seed));
      control.report(stage_event(CalibrationStage::Demonstrations, i + 1, requests.size(),
                                 "episodes", requests[i].object));
    }
  } catch (...) {
    catalog.end_session(session.uid, realtime_now_ns());
    throw;
  }
  catalog.end_session(session.uid, realtime_now_ns());
  return batch;
}

}  // namespace seedumi
