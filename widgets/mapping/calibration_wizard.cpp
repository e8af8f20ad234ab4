#include "widgets/mapping/calibration_wizard.hpp"

#include <random>
#include <system_error>

#include <QAbstractButton>

#include "core/errors.hpp"
#include "drivers/calibration/mapping_validation.hpp"
#include "widgets/mapping/calibration_pages.hpp"
#include "widgets/mapping/calibration_report_page.hpp"
#include "widgets/mapping/mapping_artifact.hpp"

namespace seedumi {

CalibrationWizard::CalibrationWizard(MappingRegistry& registry, std::filesystem::path data_root,
                                     std::string rig, QWidget* parent)
    : QWizard(parent), registry_(registry), data_root_(std::move(data_root)), rig_(std::move(rig)) {
  setWindowTitle(tr("Calibrate the mapping"));
  setObjectName("calibration_wizard");
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnStartPage);
  runner_ = new CalibrationRunner(calibration_options(scale_), this);
  setPage(RobotCheck, new RobotCheckPage(*this));
  setPage(Babbling, new BabblingPage(*this));
  setPage(Fit, new FitPage(*this));
  setPage(Replay, new ReplayPage(*this));
  setPage(FineTune, new FineTunePage(*this));
  setPage(Report, new ReportPage(*this));
  resize(1100, 820);
}

CalibrationWizard::~CalibrationWizard() {
  runner_->cancel();  // the runner's destructor joins the worker
}

void CalibrationWizard::setScale(CalibrationScale scale) {
  scale_ = scale;
}

void CalibrationWizard::setUnseenObject(std::optional<SimObject> object) {
  unseen_ = object;
}

CalibrationOptions CalibrationWizard::options() const {
  CalibrationOptions o = calibration_options(scale_);
  if (unseen_) o.unseen_objects = {*unseen_};
  return o;
}

void CalibrationWizard::prepareSession() {
  const auto wanted = std::make_pair(scale_, unseen_);
  if (session_options_ == wanted || runner_->busy()) return;
  runner_->reset(options());
  session_options_ = wanted;
  invalidateAfter(RobotCheck);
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
  if (runner_->busy()) return tr("A stage is still running");
  if (decision == CalibrationDecision::Rejected) {
    decision_ = decision;
    emit mappingRejected();
    return std::nullopt;
  }
  if (decision != CalibrationDecision::Accepted) return tr("Choose accept or reject");
  const CalibrationReport& report = runner_->session().report();
  std::random_device rd;
  const std::string uid = new_mapping_uid(realtime_now_ns(), rd());
  const std::filesystem::path folder = data_root_ / "mappings" / uid;
  MappingVerdict verdict;
  try {
    verdict = judge_report(report);
    const WrittenArtifact written = write_mapping_artifact(report, scale_, rig_, uid, folder);
    try {
      if (verdict.passed()) {
        registry_.activate(rig_, uid, folder, written.metrics_json);
      } else {
        MappingEntry e;
        e.uid = uid;
        e.rig = rig_;
        e.folder = folder;
        e.state = MappingState::Rejected;
        e.validation = MappingValidation::Failed;
        e.metrics_json = written.metrics_json;
        e.notes = verdict.why;
        e.created_ns = realtime_now_ns();
        registry_.add(e);
      }
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);  // an artifact no registry knows is clutter
      throw;
    }
  } catch (const Error& e) {
    return tr("The mapping was not accepted: %1").arg(QString::fromStdString(e.what()));
  }
  if (!verdict.passed()) {
    decision_ = CalibrationDecision::Rejected;
    stored_rejected_uid_ = uid;
    emit mappingRejected();
    return std::nullopt;
  }
  decision_ = decision;
  accepted_uid_ = uid;
  accepted_folder_ = folder;
  emit mappingAccepted(QString::fromStdString(uid));
  return std::nullopt;
}

void CalibrationWizard::reject() {
  runner_->cancel();
  QWizard::reject();
}

}  // namespace seedumi
