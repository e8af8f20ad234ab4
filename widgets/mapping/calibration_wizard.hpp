#pragma once
// The calibration wizard (paper §4): robot check -> motor babbling -> fit f_θ0
// -> human demonstrations and paired replay -> fine-tuning rounds -> report ->
// accept (the pipeline's writer stores P+ under <data root>/mappings/<uid>/ and
// makes it the rig's active mapping when it passes validation) or reject
// (nothing written). Every long page runs its stage through the
// CalibrationBackend with a progress bar and Cancel; a cancelled page can be
// run again.
#include <optional>
#include <string>

#include <QString>
#include <QWizard>

#include "widgets/mapping/calibration_backend.hpp"

namespace seedumi {

class StagePage;

enum class CalibrationDecision : std::uint8_t { Undecided = 1, Accepted, Rejected };

class CalibrationWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId : int { RobotCheck = 0, Babbling, Fit, Replay, FineTune, Report };

  // The backend must outlive the wizard.
  explicit CalibrationWizard(CalibrationBackend& backend, QWidget* parent = nullptr);
  ~CalibrationWizard() override;

  CalibrationBackend& backend() { return backend_; }
  const std::string& rig() const { return backend_.rig(); }

  // What the robot-check page chose; applied to a fresh session when leaving that page.
  void setScale(CalibrationScale scale);
  CalibrationScale scale() const { return scale_; }
  void setUnseenObject(std::optional<std::string> object);  // a catalog object name
  const std::optional<std::string>& unseenObject() const { return unseen_; }
  CalibrationOptions options() const;
  // A fresh session with options() (every stage undone) unless one with the same options exists.
  void prepareSession();

  // Runs steps through the backend; progressed / stepsFinished follow. False when busy.
  bool startSteps(std::vector<CalibrationStep> steps);

  // Pages after `id` must run again (an earlier stage ran again).
  void invalidateAfter(int id);
  StagePage* stagePage(int id) const;

  CalibrationDecision decision() const { return decision_; }
  // The accepted mapping (empty before an accept).
  const std::string& acceptedUid() const { return accepted_uid_; }
  const std::filesystem::path& acceptedFolder() const { return accepted_folder_; }
  // A P+ that failed validation and was stored as rejected on Accept (empty otherwise).
  const std::string& storedRejectedUid() const { return stored_rejected_uid_; }
  // Called by the report page on Finish. Accept: the backend stores the mapping and activates it
  // when it passes validation (judge_report); one that fails is stored as rejected, never
  // activated, and the decision is Rejected. A failure to store returns why.
  std::optional<QString> decide(CalibrationDecision decision);

 signals:
  void progressed(const seedumi::CalibrationProgress& progress);
  void stepsFinished(seedumi::StepOutcome outcome, const QString& error);
  void mappingAccepted(const QString& uid);
  void mappingRejected();

 protected:
  void reject() override;  // Cancel / Esc: stops a running stage first

 private:
  CalibrationBackend& backend_;
  CalibrationScale scale_ = CalibrationScale::Quick;
  std::optional<std::string> unseen_;
  std::optional<std::pair<CalibrationScale, std::optional<std::string>>> session_options_;
  CalibrationDecision decision_ = CalibrationDecision::Undecided;
  std::string accepted_uid_;
  std::filesystem::path accepted_folder_;
  std::string stored_rejected_uid_;
};

}  // namespace seedumi
