#pragma once
// The wizard's pages. StagePage runs some session steps on the runner's worker
// thread when shown, with a progress bar, Cancel and Run again; the concrete
// pages add what they show of the progress (traces, loss curves, per-object
// counts, the report).
#include <map>
#include <vector>

#include <QWizardPage>

#include "widgets/mapping/calibration_backend.hpp"
#include "widgets/mapping/calibration_plots.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QVBoxLayout;

namespace seedumi {

class CalibrationWizard;
class CommandTracePlot;
class LossCurvePlot;

class RobotCheckPage : public QWizardPage {
  Q_OBJECT
 public:
  explicit RobotCheckPage(CalibrationWizard& wizard);
  void initializePage() override;
  bool isComplete() const override;
  bool validatePage() override;
  void runCheck();
  bool checking() const { return checking_; }
  const RobotCheckResult& result() const { return result_; }
  QComboBox* scaleBox() const { return scale_; }
  QComboBox* unseenBox() const { return unseen_; }

 private:
  CalibrationWizard& wizard_;
  QComboBox* scale_ = nullptr;
  QComboBox* unseen_ = nullptr;
  QLabel* estimate_ = nullptr;
  QLabel* report_ = nullptr;
  void showCheck(const RobotCheckResult& result);
  RobotCheckResult result_;
  bool checked_ = false;
  bool checking_ = false;
};

class StagePage : public QWizardPage {
  Q_OBJECT
 public:
  enum class State : std::uint8_t { Idle = 0, Running, Cancelling, Done, Cancelled, Failed };

  StagePage(CalibrationWizard& wizard, int id, QString title, QString subtitle);
  void initializePage() override;  // starts the stage unless it is done
  void cleanupPage() override;     // Back: stops a running stage (earlier stages stay)
  bool isComplete() const override;

  State state() const { return state_; }
  // Runs the page's steps (again); queued while another page's cancelled run winds down.
  void run();
  void cancel();
  void markStale();  // an earlier stage ran again
  QPushButton* runButton() const { return run_button_; }
  QPushButton* cancelButton() const { return cancel_button_; }
  QProgressBar* progressBar() const { return progress_; }
  QString statusText() const;

 protected:
  virtual std::vector<CalibrationStep> steps() const = 0;
  virtual void onStarted() {}
  virtual void onProgress(const CalibrationProgress& p) = 0;
  virtual void onDone() {}
  // Where the concrete page puts its views (below the status line and progress bar).
  QVBoxLayout* body() const { return body_; }
  void setStatus(const QString& text);
  void setProgress(std::size_t done, std::size_t total);
  // Done without a run of its own (the fine-tuning page's first round ran on the replay page).
  void markDone();
  CalibrationWizard& wizard_;

 private:
  void startNow();
  void finished(StepOutcome outcome, const QString& error);
  int id_;
  State state_ = State::Idle;
  bool owns_run_ = false;  // the runner's current run is this page's
  bool pending_ = false;   // run() while the runner was busy
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* run_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QVBoxLayout* body_ = nullptr;
};

class BabblingPage : public StagePage {
  Q_OBJECT
 public:
  explicit BabblingPage(CalibrationWizard& wizard);
  CommandTracePlot* traces() const { return traces_; }

 protected:
  std::vector<CalibrationStep> steps() const override { return {CalibrationStep::Babble}; }
  void onStarted() override;
  void onProgress(const CalibrationProgress& p) override;
  void onDone() override;

 private:
  CommandTracePlot* traces_ = nullptr;
};

class FitPage : public StagePage {
  Q_OBJECT
 public:
  explicit FitPage(CalibrationWizard& wizard);
  LossCurvePlot* lossPlot() const { return loss_; }

 protected:
  std::vector<CalibrationStep> steps() const override { return {CalibrationStep::FitInitial}; }
  void onStarted() override;
  void onProgress(const CalibrationProgress& p) override;
  void onDone() override;

 private:
  LossCurvePlot* loss_ = nullptr;
  std::vector<double> train_, val_;
};

class ReplayPage : public StagePage {
  Q_OBJECT
 public:
  explicit ReplayPage(CalibrationWizard& wizard);
  QTableWidget* objectTable() const { return table_; }

 protected:
  std::vector<CalibrationStep> steps() const override {
    return {CalibrationStep::Demonstrate, CalibrationStep::RefineRound};
  }
  void onStarted() override;
  void onProgress(const CalibrationProgress& p) override;
  void onDone() override;

 private:
  // Demonstrations or replays of one object, counted here (the table only shows them).
  struct Count {
    int done = 0;
    int total = 0;
  };
  struct ObjectRow {
    int row = 0;
    Count demos;
    Count replays;
  };
  void bump(const std::string& object, int column);
  void show(int row, int column, const Count& count);
  QTableWidget* table_ = nullptr;
  std::map<std::string, ObjectRow> objects_;
};

class FineTunePage : public StagePage {
  Q_OBJECT
 public:
  explicit FineTunePage(CalibrationWizard& wizard);
  void initializePage() override;  // the first round ran with the replay page: show it
  QPushButton* moreButton() const { return more_; }
  LossCurvePlot* finetunePlot() const { return finetune_; }
  LossCurvePlot* forwardPlot() const { return forward_; }
  void oneMoreRound();

 protected:
  std::vector<CalibrationStep> steps() const override { return {CalibrationStep::RefineRound}; }
  void onStarted() override;
  void onProgress(const CalibrationProgress& p) override;
  void onDone() override;

 private:
  void showRounds();
  LossCurvePlot* forward_ = nullptr;
  LossCurvePlot* finetune_ = nullptr;
  QTableWidget* rounds_ = nullptr;
  QPushButton* more_ = nullptr;
  std::vector<double> live_g_, live_ft_;
  std::vector<PlotSeries> cached_g_, cached_ft_;  // the finished rounds, for redraws during a run
};

}  // namespace seedumi
