#pragma once
// The "Evaluation" dock (paper Table 1): pick or define a campaign (tasks x backbones x
// conditions x N rollouts, each cell bound to a policy), run it cell by cell, pause and resume
// (the state lives in the catalog, so a crash or a restart loses nothing filed), and watch the
// matrix of success rates with Wilson intervals fill in; the P+ - P- lift and every rollout
// below it; "Report…" writes the Markdown, CSV and PNG `seedumi eval report` writes.
// "Operator-paced on the live rig" runs it on the studio's rig instead of the lockstep sim: the
// panel shows the operator's prompt (which cell, which rollout, what to do) with Start rollout,
// Stop during a rollout, and Success / Failure after it.
#include <string>

#include <QWidget>

#include "widgets/eval/eval_backend.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace seedumi {

class CampaignDialog;

class EvalPanel : public QWidget {
  Q_OBJECT
 public:
  // The backend must outlive the panel.
  explicit EvalPanel(EvalBackend& backend, QWidget* parent = nullptr);

  // Re-reads the campaign list and the selected campaign's state from the catalog.
  void refresh();
  bool selectCampaign(const std::string& name);
  std::string selectedCampaign() const;
  // Runs or resumes the selected campaign; false (reason shown) when it cannot start.
  bool run();
  void pause();
  // Writes the report files into `dir`; false with the reason shown.
  bool writeReport(const QString& dir);
  // Opens the definition form (non-modal); the panel selects what it defines.
  CampaignDialog* openDefinition();
  // Defines a campaign from a JSON file; false with the reason shown.
  bool defineFromFile(const QString& file);

  QComboBox* campaignBox() const { return campaigns_; }
  QTableWidget* matrixTable() const { return matrix_; }
  QTableWidget* rolloutsTable() const { return rollouts_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* liftLabel() const { return lift_; }
  QLabel* messageLabel() const { return message_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* pauseButton() const { return pause_; }
  QCheckBox* operatorBox() const { return operator_; }
  QLabel* promptLabel() const { return prompt_; }
  QPushButton* startRolloutButton() const { return start_rollout_; }
  QPushButton* stopRolloutButton() const { return stop_rollout_; }
  QPushButton* successButton() const { return success_; }
  QPushButton* failureButton() const { return failure_; }

 private:
  void showState();
  void updateButtons();
  void showPrompt(const OperatorPrompt& prompt);
  void answer(OperatorAnswer a);
  bool startRun(const std::string& name);
  void buildOperatorRow();

  EvalBackend& backend_;
  QComboBox* campaigns_ = nullptr;
  QPushButton* define_ = nullptr;
  QPushButton* open_file_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* pause_ = nullptr;
  QPushButton* report_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* matrix_ = nullptr;
  QLabel* lift_ = nullptr;
  QTableWidget* rollouts_ = nullptr;
  QLabel* message_ = nullptr;
  QCheckBox* operator_ = nullptr;
  QWidget* operator_row_ = nullptr;
  QLabel* prompt_ = nullptr;
  QPushButton* start_rollout_ = nullptr;
  QPushButton* stop_rollout_ = nullptr;
  QPushButton* success_ = nullptr;
  QPushButton* failure_ = nullptr;
  OperatorPrompt::Step step_ = OperatorPrompt::Step::None;
  std::string running_;  // the campaign a run is going on, empty when none
};

}  // namespace seedumi
