#pragma once
// The Evaluation panel's backend over the campaign pipeline (app/pipelines/eval): definitions,
// state and reports from the session's catalog on the GUI thread; a run on a worker thread with
// its own catalog connection (on the offline sim robot, beside the live rig), every callback
// queued back to the GUI thread. The catalog is the state: pausing or quitting mid-run loses no
// filed rollout, and Run again resumes. Destroying the backend ends the rollout in progress
// safely and waits for it.
#include <QObject>
#include <thread>

#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/eval/eval_backend.hpp"

namespace seedumi::studio {

class StudioEvalBackend final : public QObject, public EvalBackend {
  Q_OBJECT
 public:
  StudioEvalBackend(DataRoot root, Catalog& gui_catalog, QObject* parent = nullptr);
  ~StudioEvalBackend() override;

  EvalChoices choices() const override;
  std::vector<std::string> campaigns() const override;
  CampaignState state(const std::string& name) const override;
  std::string define(const std::string& campaign_json,
                     const std::filesystem::path& base_dir) override;
  bool start(const std::string& name, ChangedFn changed, FinishedFn finished) override;
  void pause() override { cancel_.cancel(); }
  bool busy() const override { return busy_; }
  std::filesystem::path write_report(const std::string& name,
                                     const std::filesystem::path& dir) override;

 private:
  DataRoot root_;
  Catalog& gui_catalog_;
  CancelSource cancel_;
  bool busy_ = false;  // GUI thread only
  std::thread worker_;
};

}  // namespace seedumi::studio
