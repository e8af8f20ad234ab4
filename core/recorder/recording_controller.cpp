#include "core/recorder/recording_controller.hpp"

#include "core/errors.hpp"
#include "core/recorder/episode_lifecycle.hpp"

namespace seedumi {

RecordingController::RecordingController(EpisodeStore& store, Catalog& catalog, StreamHub& hub,
                                         RecorderOptions options, std::string station,
                                         std::string rig)
    : store_(store),
      catalog_(catalog),
      hub_(hub),
      options_(std::move(options)),
      rig_(std::move(rig)),
      rng_(std::random_device{}()) {
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, static_cast<std::uint32_t>(rng_()));
  session.station = std::move(station);
  catalog_.create_session(session);
  session_uid_ = session.uid;
}

RecordingController::~RecordingController() {
  try {
    if (recording()) stop_episode();
    catalog_.end_session(session_uid_, realtime_now_ns());
  } catch (const std::exception&) {
    // Never throw from a destructor; an unfinished episode is recovered on the next start.
  }
}

std::optional<std::string> RecordingController::current_uid() const {
  if (!recording()) return std::nullopt;
  return record_.uid;
}

EpisodeHeader RecordingController::make_header(
    const EpisodeRecord& record, const std::map<std::string, std::string>& extra) const {
  EpisodeHeader h;
  h.episode_uid = record.uid;
  h.session_uid = record.session_uid;
  h.kind = std::string(episode_kind_name(record.kind));
  h.task = record.task;
  h.object = record.object;
  h.operator_name = record.operator_name;
  h.rig = rig_;
  h.mapping_uid = record.mapping_uid;
  h.start_anchor = ClockAnchor::now();
  h.extra = extra;
  return h;
}

void RecordingController::emit_event(EventKind kind, const std::string& text) {
  EventSample e;
  e.t = {kNoDeviceTime, monotonic_now_ns()};
  e.kind = kind;
  e.text = text;
  hub_.on_event(e);
}

std::string RecordingController::start_episode(const EpisodeRequest& request) {
  if (recording())
    throw ConfigError("episode " + record_.uid + " is still recording: stop it first");
  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, static_cast<std::uint32_t>(rng_()));
  record.session_uid = session_uid_;
  record.kind = request.kind;
  record.task = request.task;
  record.object = request.object;
  record.operator_name = request.operator_name;
  record.notes = request.notes;
  record.mapping_uid = request.mapping_uid;

  StartedEpisode started =
      start_episode_files(store_, catalog_, record, [&](const std::filesystem::path& dir) {
        return std::make_shared<Recorder>(dir, make_header(record, request.header_extra), options_);
      });
  record_ = record;
  staged_ = std::move(started.staged);
  recorder_ = std::move(started.recorder);
  started_monotonic_ns_ = monotonic_now_ns();
  hub_.attach_recorder(recorder_);
  emit_event(EventKind::Start, record.uid);
  return record.uid;
}

void RecordingController::set_rig(std::string rig) {
  if (recording())
    throw ConfigError("episode " + record_.uid + " is still recording on rig '" + rig_ +
                      "': stop it before changing the rig");
  rig_ = std::move(rig);
}

void RecordingController::mark(const std::string& text) {
  emit_event(EventKind::Mark, text);
}

EpisodeSummary RecordingController::stop_episode() {
  if (!recording()) throw ConfigError("no episode is recording");
  const TimeNs stop_ns = monotonic_now_ns();
  emit_event(EventKind::Stop, record_.uid);
  hub_.detach_recorder();
  std::shared_ptr<Recorder> recorder = std::move(recorder_);
  recorder_.reset();
  StagedEpisode staged = std::move(*staged_);
  staged_.reset();

  EpisodeSummary summary;
  summary.uid = record_.uid;
  summary.duration_ns = stop_ns - started_monotonic_ns_;
  std::optional<EpisodeFooter> footer;
  try {
    footer = recorder->stop();
  } catch (const std::exception& e) {
    summary.error = e.what();
  }
  const bool failed = recorder->failed();
  if (failed && summary.error.empty()) summary.error = recorder->failure();
  recorder.reset();

  if (footer) summary.streams = footer->streams;
  const SettledEpisode settled =
      settle_episode_files(store_, catalog_, record_.uid, std::move(staged),
                           footer ? FilesClosed::Cleanly : FilesClosed::NotClosed,
                           failed ? EpisodeStatus::Recovered : EpisodeStatus::Complete,
                           footer ? footer->end_realtime_ns : realtime_now_ns());
  summary.status = settled.status;
  summary.folder = settled.folder;
  if (!settled.error.empty()) summary.error += (summary.error.empty() ? "" : "; ") + settled.error;
  summary.stop_to_ready_ns = monotonic_now_ns() - stop_ns;
  return summary;
}

}  // namespace seedumi
