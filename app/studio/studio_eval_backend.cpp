#include "app/studio/studio_eval_backend.hpp"

#include <QMetaObject>
#include <algorithm>
#include <fstream>
#include <memory>

#include "app/pipelines/eval/eval_charts.hpp"
#include "app/pipelines/eval/eval_run.hpp"
#include "app/pipelines/eval/operator_run.hpp"
#include "app/studio/studio_operator_gate.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/errors.hpp"
#include "core/eval/eval_report.hpp"
#include "core/storage/episode_store.hpp"
#include "drivers/rig/rig_factory.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

namespace seedumi::studio {
namespace {

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw IoError("cannot write " + file.string());
}

// The sim tasks a campaign can run on: the task files next to the default one.
std::vector<std::string> sim_tasks() {
  std::vector<std::string> out;
  const std::filesystem::path dir = default_task_file("spray").parent_path();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".json") out.push_back(entry.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string end_message(const EvalRunResult& r) {
  switch (r.end) {
    case EvalRunEnd::Complete:
      return {};
    case EvalRunEnd::Cancelled:
      return "Paused after the rollout in progress: " + std::to_string(r.done) + " of " +
             std::to_string(r.planned) + " rollouts done; Run resumes.";
    case EvalRunEnd::CellStopped:
      return "Stopped: " + r.reason + " (fix it and Run again; nothing filed is lost)";
    case EvalRunEnd::Paused:
      return "Paused by the operator (" + r.reason + "): " + std::to_string(r.done) + " of " +
             std::to_string(r.planned) + " rollouts done; Run resumes.";
    case EvalRunEnd::EStopped:
      return "E-stopped: " + r.reason + " (the hand was disabled; nothing filed is lost)";
  }
  return {};
}

}  // namespace

StudioEvalBackend::StudioEvalBackend(DataRoot root, Catalog& gui_catalog, StudioRig* rig,
                                     QObject* parent)
    : QObject(parent), root_(std::move(root)), gui_catalog_(gui_catalog), rig_(rig) {}

StudioEvalBackend::~StudioEvalBackend() {
  cancel_.cancel();
  if (worker_.joinable()) worker_.join();
}

EvalChoices StudioEvalBackend::choices() const {
  EvalChoices c;
  c.tasks = sim_tasks();
  for (const MappingRecord& m : gui_catalog_.mappings()) {
    if (m.status == MappingStatus::Rejected) continue;
    const std::string label =
        m.uid + (m.validation == MappingValidation::Passed ? std::string()
                                                           : std::string(" (not validated)"));
    if (m.kind == "p_minus") c.p_minus_mappings.emplace_back(m.uid, label);
    if (m.kind == "p_plus") c.p_plus_mappings.emplace_back(m.uid, label);
  }
  return c;
}

std::vector<std::string> StudioEvalBackend::campaigns() const {
  std::vector<std::string> out;
  for (const EvalCampaignRecord& r : gui_catalog_.campaigns()) out.push_back(r.name);
  return out;
}

CampaignState StudioEvalBackend::state(const std::string& name) const {
  return load_campaign_state(gui_catalog_, name);
}

std::string StudioEvalBackend::define(const std::string& campaign_json,
                                      const std::filesystem::path& base_dir) {
  const Campaign campaign = parse_campaign(campaign_json, "the campaign", base_dir);
  register_campaign(gui_catalog_, campaign);
  return campaign.name;
}

void StudioEvalBackend::launch(RunFn run, ChangedFn changed, FinishedFn finished) {
  busy_ = true;
  auto on_changed = std::make_shared<ChangedFn>(std::move(changed));
  auto on_finished = std::make_shared<FinishedFn>(std::move(finished));
  worker_ = std::thread([this, run = std::move(run), on_changed, on_finished] {
    std::string message;
    try {
      EpisodeStore store(root_);
      Catalog catalog(root_.catalog_path());  // a catalog belongs to one thread
      message = end_message(run(store, catalog, [this, on_changed](const EvalRunEvent&) {
        QMetaObject::invokeMethod(
            this,
            [on_changed] {
              if (*on_changed) (*on_changed)();
            },
            Qt::QueuedConnection);
      }));
    } catch (const std::exception& e) {
      message = std::string("Stopped: ") + e.what();
    }
    QMetaObject::invokeMethod(
        this,
        [this, on_finished, message] {
          busy_ = false;
          if (*on_finished) (*on_finished)(message);
        },
        Qt::QueuedConnection);
  });
}

bool StudioEvalBackend::start(const std::string& name, ChangedFn changed, FinishedFn finished) {
  if (busy_) return false;
  if (worker_.joinable()) worker_.join();  // the last run said finished already
  const Campaign campaign = load_campaign(gui_catalog_, name);  // throws naming it
  cancel_.reset();
  launch(
      [this, campaign](EpisodeStore& store, Catalog& catalog, const EvalRunProgress& progress) {
        const EvalPolicyFactory factory = catalog_policy_factory(root_, catalog, campaign);
        return run_campaign(store, catalog, campaign, factory, cancel_.token(), progress);
      },
      std::move(changed), std::move(finished));
  return true;
}

std::string StudioEvalBackend::operator_unavailable() const {
  if (rig_ == nullptr) return "the studio has no live rig here";
  Rig* devices = rig_->devices();
  if (devices == nullptr || !devices->hand() || !devices->arm() || !rig_->has_camera())
    return "the studio's rig '" + rig_->name() +
           "' has no robot hand, arm and camera for policy rollouts";
  return {};
}

bool StudioEvalBackend::start_operator(const std::string& name, ChangedFn changed,
                                       FinishedFn finished, PromptFn prompt) {
  if (busy_) return false;
  if (const std::string why = operator_unavailable(); !why.empty()) throw ConfigError(why);
  if (rig_->teleop() != nullptr)
    throw ConfigError("teleoperation holds the hand: stop it in the Session panel first");
  if (worker_.joinable()) worker_.join();
  const Campaign campaign = load_campaign(gui_catalog_, name);  // throws naming it
  // The sim's robot follows the program's commands, as for teleoperation (a real rig's always do).
  if (rig_->is_sim()) rig_->rebuild(rig_->running_task(), StudioRobotDrive::Teleoperation);
  rig_->rollout_estop().store(false);
  cancel_.reset();
  gate_ = std::make_unique<StudioOperatorGate>(this, std::make_shared<PromptFn>(std::move(prompt)),
                                               cancel_.token(), &rig_->rollout_estop());
  rig_->set_rollout_holds_hand(true);
  launch(
      [this, campaign](EpisodeStore& store, Catalog& catalog, const EvalRunProgress& progress) {
        RecorderOptions ropts;
        ropts.video = VideoMode::Record;
        RecordingController recording(store, catalog, rig_->hub(), ropts, "eval " + campaign.name,
                                      rig_->name());
        Rig* devices = rig_->devices();
        LiveRolloutRig live{*devices->hand(), devices->arm().get(), rig_->rollout_tap(), recording,
                            catalog,          rig_->name()};
        const LiveRolloutControl control{cancel_.token(), &gate_->flags().pause(),
                                         &gate_->flags().stop(), &rig_->rollout_estop()};
        const EvalPolicyFactory factory = catalog_policy_factory(root_, catalog, campaign);
        // Released however the run ends (an exception included).
        struct HandHeld {
          StudioRig* rig;
          ~HandHeld() { rig->set_rollout_holds_hand(false); }
        } held{rig_};
        return run_operator_campaign(catalog, campaign, factory, live, *gate_, control, progress);
      },
      std::move(changed), std::move(finished));
  return true;
}

void StudioEvalBackend::answer(OperatorAnswer a) {
  if (gate_ && busy_) gate_->answer(a);
}

std::filesystem::path StudioEvalBackend::write_report(const std::string& name,
                                                      const std::filesystem::path& dir) {
  const EvalReport report = build_report(load_campaign_state(gui_catalog_, name));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
  write_text(dir / "report.md", report_markdown(report));
  write_text(dir / "report.csv", report_csv(report));
  const std::filesystem::path png = dir / "report.png";
  write_report_png(report, png);
  return png;
}

}  // namespace seedumi::studio
