#include "widgets/mapping/calibration_wizard.hpp"

#include <QPointer>

#include "core/errors.hpp"
#include "widgets/mapping/calibration_pages.hpp"
#include "widgets/mapping/calibration_report_page.hpp"

namespace seedumi {

CalibrationWizard::CalibrationWizard(CalibrationBackend& backend, QWidget* parent)
    : QWizard(parent), backend_(backend) {
  setWindowTitle(tr("Calibrate the mapping"));
  setObjectName("calibration_wizard");
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnStartPage);
  backend_.reset(scale_, calibration_options(scale_));
  setPage(RobotCheck, new RobotCheckPage(*this));
  setPage(Babbling, new BabblingPage(*this));
  setPage(Fit, new FitPage(*this));
  setPage(Replay, new ReplayPage(*this));
  setPage(FineTune, new FineTunePage(*this));
  setPage(Report, new ReportPage(*this));
  resize(1100, 820);
}

CalibrationWizard::~CalibrationWizard() {
  backend_.cancel();  // the backend outlives us and drops callbacks to a deleted wizard
}

void CalibrationWizard::setScale(CalibrationScale scale) {
  scale_ = scale;
}

void CalibrationWizard::setUnseenObject(std::optional<std::string> object) {
  unseen_ = std::move(object);
}

CalibrationOptions CalibrationWizard::options() const {
  CalibrationOptions o = calibration_options(scale_);
  if (unseen_) o.unseen_objects = {*unseen_};
  return o;
}

void CalibrationWizard::prepareSession() {
  const auto wanted = std::make_pair(scale_, unseen_);
  if (session_options_ == wanted || backend_.busy()) return;
  backend_.reset(scale_, options());
  session_options_ = wanted;
  invalidateAfter(RobotCheck);
}

bool CalibrationWizard::startSteps(std::vector<CalibrationStep> steps) {
  // The callbacks may outlive the wizard (the backend belongs to the panel): guard them.
  QPointer<CalibrationWizard> self(this);
  return backend_.start(
      std::move(steps),
      [self](const CalibrationProgress& p) {
        if (self) emit self->progressed(p);
      },
      [self](StepOutcome outcome, const std::string& error) {
        if (self) emit self->stepsFinished(outcome, QString::fromStdString(error));
      });
}

StagePage* CalibrationWizard::stagePage(int id) const {
  return qobject_cast<StagePage*>(page(id));
}

void CalibrationWizard::invalidateAfter(int id) {
  for (int later = id + 1; later <= Report; ++later)
    if (StagePage* p = stagePage(later)) p->markStale();
  decision_ = CalibrationDecision::Undecided;
}

std::optional<QString> CalibrationWizard::decide(CalibrationDecision decision) {
  if (backend_.busy()) return tr("A stage is still running");
  if (decision == CalibrationDecision::Rejected) {
    decision_ = decision;
    emit mappingRejected();
    return std::nullopt;
  }
  if (decision != CalibrationDecision::Accepted) return tr("Choose accept or reject");
  AcceptedMapping stored;
  try {
    stored = backend_.accept();
  } catch (const Error& e) {
    return tr("The mapping was not accepted: %1").arg(QString::fromStdString(e.what()));
  }
  if (!stored.verdict.passed()) {
    decision_ = CalibrationDecision::Rejected;
    stored_rejected_uid_ = stored.uid;
    emit mappingRejected();
    return std::nullopt;
  }
  decision_ = decision;
  accepted_uid_ = stored.uid;
  accepted_folder_ = stored.folder;
  emit mappingAccepted(QString::fromStdString(stored.uid));
  return std::nullopt;
}

void CalibrationWizard::reject() {
  backend_.cancel();
  QWizard::reject();
}

}  // namespace seedumi
