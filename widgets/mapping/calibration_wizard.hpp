#pragma once
// The calibration wizard (paper §4): robot check -> motor babbling -> fit f_θ0
// -> human demonstrations and paired replay -> fine-tuning rounds -> report ->
// accept (the P+ artifact is written under <data root>/mappings/<uid>/ and made
// the rig's active mapping through the registry) or reject (nothing written).
// Every long page runs its stage on the CalibrationRunner's worker thread with
// a progress bar and Cancel; a cancelled page can be run again.
#include <filesystem>
#include <optional>
#include <string>

#include <QWizard>

#include "drivers/calibration/calibration_pipeline.hpp"
#include "widgets/mapping/calibration_runner.hpp"
#include "widgets/mapping/mapping_registry.hpp"

namespace seedumi {

class StagePage;

enum class CalibrationDecision : std::uint8_t { Undecided, Accepted, Rejected };

class CalibrationWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId : int { RobotCheck = 0, Babbling, Fit, Replay, FineTune, Report };

  // The registry must outlive the wizard. data_root: where mappings/<uid>/ is written.
  CalibrationWizard(MappingRegistry& registry, std::filesystem::path data_root, std::string rig,
                    QWidget* parent = nullptr);
  ~CalibrationWizard() override;

  CalibrationRunner& runner() { return *runner_; }
  const std::string& rig() const { return rig_; }
  const std::filesystem::path& dataRoot() const { return data_root_; }
  MappingRegistry& registry() { return registry_; }

  // What the robot-check page chose; applied to a fresh session when leaving that page.
  void setScale(CalibrationScale scale);
  CalibrationScale scale() const { return scale_; }
  void setUnseenObject(std::optional<SimObject> object);
  std::optional<SimObject> unseenObject() const { return unseen_; }
  CalibrationOptions options() const;
  // A fresh session with options() (every stage undone) unless one with the same options exists.
  void prepareSession();

  // Pages after `id` must run again (an earlier stage ran again).
  void invalidateAfter(int id);
  StagePage* stagePage(int id) const;

  CalibrationDecision decision() const { return decision_; }
  // The accepted mapping (empty before an accept).
  const std::string& acceptedUid() const { return accepted_uid_; }
  const std::filesystem::path& acceptedFolder() const { return accepted_folder_; }
  // A P+ that failed validation and was stored as rejected on Accept (empty otherwise).
  const std::string& storedRejectedUid() const { return stored_rejected_uid_; }
  // Called by the report page on Finish. Accept: writes the artifact and activates it when it
  // passes validation (judge_report); one that fails is stored as rejected, never activated, and
  // the decision is Rejected. A failure to write leaves the registry as it was and returns why.
  std::optional<QString> decide(CalibrationDecision decision);

 signals:
  void mappingAccepted(const QString& uid);
  void mappingRejected();

 protected:
  void reject() override;  // Cancel / Esc: stops a running stage first

 private:
  MappingRegistry& registry_;
  std::filesystem::path data_root_;
  std::string rig_;
  CalibrationRunner* runner_ = nullptr;
  CalibrationScale scale_ = CalibrationScale::Quick;
  std::optional<SimObject> unseen_;
  std::optional<std::pair<CalibrationScale, std::optional<SimObject>>> session_options_;
  CalibrationDecision decision_ = CalibrationDecision::Undecided;
  std::string accepted_uid_;
  std::filesystem::path accepted_folder_;
  std::string stored_rejected_uid_;
};

}  // namespace seedumi
