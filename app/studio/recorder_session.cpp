#include "app/studio/recorder_session.hpp"

#include <QCoreApplication>

namespace seedumi::studio {
namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

}  // namespace

RecorderSession::RecorderSession(const std::optional<std::filesystem::path>& data_dir,
                                 StreamHub& hub, const std::string& rig_name,
                                 RecorderOptions options) {
  DataRoot root = DataRoot::resolve(data_dir);
  root.ensure_writable();
  store_ = std::make_unique<EpisodeStore>(root);
  catalog_ = std::make_unique<Catalog>(root.catalog_path());
  recovered_ = recover_abandoned(*store_, *catalog_);
  controller_ = std::make_unique<RecordingController>(*store_, *catalog_, hub, std::move(options),
                                                      "studio", rig_name);
}

RecorderSession::~RecorderSession() = default;

std::vector<SessionChoice> RecorderSession::tasks() const {
  std::vector<SessionChoice> out;
  for (const TaskRecord& t : catalog_->tasks()) out.push_back({q(t.name), q(t.title)});
  return out;
}

std::vector<SessionChoice> RecorderSession::objects() const {
  // An episode may have no object (the tasks bring their own); the empty choice says so.
  std::vector<SessionChoice> out{
      {QString(), QCoreApplication::translate("seedumi::studio", "none")}};
  for (const ObjectRecord& o : catalog_->objects()) out.push_back({q(o.name), q(o.title)});
  return out;
}

QString RecorderSession::start_episode(const SessionEpisodeRequest& request) {
  EpisodeRequest r;
  r.kind = setup_.method == CollectionMethod::Teleoperation ? EpisodeKind::Teleoperation
                                                            : EpisodeKind::HumanDemo;
  r.task = request.task.toStdString();
  r.object = request.object.toStdString();
  r.operator_name = request.operator_name.toStdString();
  prepare_task_episode(r);  // a sim task: its catalog task, a fresh demo, the mapping uid
  const QString uid = q(controller_->start_episode(r));
  recording_ = true;
  note_task_start();
  return uid;
}

SessionEpisodeResult RecorderSession::stop_episode() {
  // The verdict goes into the events stream before the recorder closes it.
  const std::optional<SessionVerdict> verdict = task_verdict_for_episode();
  recording_ = false;
  const EpisodeSummary s = controller_->stop_episode();
  folders_.push_back(s.folder);
  SessionEpisodeResult out;
  out.uid = q(s.uid);
  out.status = q(std::string(episode_status_name(s.status)));
  out.duration_s = double(s.duration_ns) * 1e-9;
  out.folder = QString::fromStdString(s.folder.string());
  out.error = q(s.error);
  out.method = setup_.method;
  out.verdict = verdict;
  if (verdict) {
    // The detector labels the episode; the operator's S/F later simply overwrite it.
    catalog_->set_success(s.uid, verdict->outcome == VerdictOutcome::Success);
    catalog_->set_notes(s.uid, "detector " + verdict->detector.toStdString() + ": " +
                                   verdict->reason.toStdString());
  }
  return out;
}

void RecorderSession::set_success(const QString& uid, std::optional<bool> success) {
  catalog_->set_success(uid.toStdString(), success);
}

void RecorderSession::discard(const QString& uid) {
  catalog_->discard(uid.toStdString());
}

}  // namespace seedumi::studio
