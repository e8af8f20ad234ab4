// The wizard's cancel and reject paths at tiny scale: cancelling babbling
// keeps the page re-runnable and a second run completes; an unseen object is
// left out of paired training; rejecting the report activates nothing and
// writes no artifact.
#include <QPushButton>
#include <QRadioButton>
#include <QTableWidget>
#include <QtTest>

#include "app/studio/catalog_mapping_registry.hpp"
#include "app/studio/studio_calibration_backend.hpp"
#include "core/catalog/catalog.hpp"
#include "tests/widgets/mapping/wizard_test_util.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

class TstWizardCancelReject : public QObject {
  Q_OBJECT
 private slots:
  void cancelBabblingThenRerunThenReject();
};

void TstWizardCancelReject::cancelBabblingThenRerunThenReject() {
  const fs::path root = test::fresh_root("cancel_reject");
  Catalog catalog(root / "catalog.sqlite");
  CatalogMappingRegistry registry(catalog, root);
  studio::StudioCalibrationBackend backend(DataRoot(root), catalog, "sim");
  CalibrationWizard wizard(backend);
  test::choose_tiny(wizard);
  auto* check = qobject_cast<RobotCheckPage*>(wizard.page(CalibrationWizard::RobotCheck));
  check->unseenBox()->setCurrentIndex(check->unseenBox()->findData(QStringLiteral("sponge_block")));
  wizard.show();
  QVERIFY(QTest::qWaitForWindowExposed(&wizard));
  test::wait_robot_check(wizard);

  test::press_next(wizard);
  auto* babbling = qobject_cast<BabblingPage*>(wizard.currentPage());
  QVERIFY(babbling != nullptr);
  QCOMPARE(babbling->state(), StagePage::State::Running);
  QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
  // Cancel once the worker has reported some progress.
  QTRY_VERIFY_WITH_TIMEOUT(
      babbling->progressBar()->maximum() > 0 && babbling->progressBar()->value() > 0,
      test::kStageTimeoutMs);
  QTest::mouseClick(babbling->cancelButton(), Qt::LeftButton);
  QTRY_COMPARE_WITH_TIMEOUT(babbling->state(), StagePage::State::Cancelled, test::kStageTimeoutMs);
  QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
  QVERIFY(babbling->runButton()->isEnabled());
  QCOMPARE(wizard.backend().report().babbling_samples, std::size_t(0));
  QTest::mouseClick(babbling->runButton(), Qt::LeftButton);
  test::wait_done(babbling);
  QVERIFY(wizard.backend().report().babbling_samples > 100000);

  test::press_next(wizard);
  test::wait_done(wizard.stagePage(CalibrationWizard::Fit));
  test::press_next(wizard);
  auto* replay = qobject_cast<ReplayPage*>(wizard.currentPage());
  test::wait_done(replay);
  // The unseen object: validation and test grasps only (1 + 1), no replay.
  bool found = false;
  for (int row = 0; row < replay->objectTable()->rowCount(); ++row) {
    if (replay->objectTable()->item(row, 0)->text() != QLatin1String("sponge_block")) continue;
    found = true;
    QCOMPARE(replay->objectTable()->item(row, 2)->text(), QStringLiteral("2 / 2"));
    QCOMPARE(replay->objectTable()->item(row, 3)->text(), QStringLiteral("\u2013"));
  }
  QVERIFY(found);
  QCOMPARE(wizard.backend().report().train_seeds.size(), backend.calibration_objects().size() - 1);

  test::press_next(wizard);
  QVERIFY(wizard.stagePage(CalibrationWizard::FineTune)->isComplete());
  test::press_next(wizard);
  auto* report = qobject_cast<ReportPage*>(wizard.currentPage());
  test::wait_done(report);
  QTest::mouseClick(report->rejectButton(), Qt::LeftButton);
  QTest::mouseClick(wizard.button(QWizard::FinishButton), Qt::LeftButton);

  QCOMPARE(wizard.decision(), CalibrationDecision::Rejected);
  QVERIFY(wizard.acceptedUid().empty());
  QVERIFY(!registry.active("sim").has_value());
  QVERIFY(registry.models().empty());
  QVERIFY(!fs::exists(root / "mappings"));
}

QTEST_MAIN(TstWizardCancelReject)
#include "tst_wizard_cancel_reject.moc"
