#pragma once
// The Evaluation panel's backend over the campaign pipeline (app/pipelines/eval): definitions,
// state and reports from the session's catalog on the GUI thread; a run on a worker thread with
// its own catalog connection (on the offline sim robot, beside the live rig), every callback
// queued back to the GUI thread. The catalog is the state: pausing or quitting mid-run loses no
// filed rollout, and Run again resumes. Destroying the backend ends the rollout in progress
// safely and waits for it.
//
// Operator mode (start_operator): the campaign runs on the studio's own live rig instead, rollout
// by rollout through the dock's prompts (StudioOperatorGate). On the sim the rig is rebuilt with
// its robot driven externally (as for teleoperation), the rollouts are recorded in a session of
// their own on the rig's hub, and the studio's e-stop disables the hand during a rollout.
#include <QObject>
#include <memory>
#include <thread>

#include "app/pipelines/eval/eval_run.hpp"
#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/eval/eval_backend.hpp"

namespace seedumi::studio {

class StudioOperatorGate;
class StudioRig;

class StudioEvalBackend final : public QObject, public EvalBackend {
  Q_OBJECT
 public:
  // `rig` (may be null: no operator mode) must outlive the backend.
  StudioEvalBackend(DataRoot root, Catalog& gui_catalog, StudioRig* rig = nullptr,
                    QObject* parent = nullptr);
  ~StudioEvalBackend() override;

  EvalChoices choices() const override;
  std::vector<std::string> campaigns() const override;
  CampaignState state(const std::string& name) const override;
  std::string define(const std::string& campaign_json,
                     const std::filesystem::path& base_dir) override;
  bool start(const std::string& name, ChangedFn changed, FinishedFn finished) override;
  void pause() override { cancel_.cancel(); }
  bool busy() const override { return busy_; }
  std::string operator_unavailable() const override;
  bool start_operator(const std::string& name, ChangedFn changed, FinishedFn finished,
                      PromptFn prompt) override;
  void answer(OperatorAnswer answer) override;
  std::filesystem::path write_report(const std::string& name,
                                     const std::filesystem::path& dir) override;

 private:
  // Runs `run` on the worker thread with its own store and catalog; progress and the end are
  // queued to the GUI thread.
  using RunFn = std::function<EvalRunResult(EpisodeStore&, Catalog&, const EvalRunProgress&)>;
  void launch(RunFn run, ChangedFn changed, FinishedFn finished);

  DataRoot root_;
  Catalog& gui_catalog_;
  StudioRig* rig_;
  std::unique_ptr<StudioOperatorGate> gate_;  // operator runs; GUI thread creates it
  CancelSource cancel_;
  bool busy_ = false;  // GUI thread only
  std::thread worker_;
};

}  // namespace seedumi::studio
