// The wizard over a fake backend paced by step(): the robot check arrives off the call, a
// stage's progress moves the page's bar event by event, Cancel ends a stage as Cancelled and
// keeps it re-runnable, and the pages read the calibration objects by their catalog names.
#include <QComboBox>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include "tests/widgets/mapping/fake_calibration_backend.hpp"
#include "widgets/mapping/calibration_pages.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

using namespace seedumi;

class TstWizardFakeBackend : public QObject {
  Q_OBJECT
 private slots:
  void robotCheckThenBabblingPacedByStep();
};

void TstWizardFakeBackend::robotCheckThenBabblingPacedByStep() {
  test::FakeCalibrationBackend backend;
  CalibrationWizard wizard(backend);
  auto* check = qobject_cast<RobotCheckPage*>(wizard.page(CalibrationWizard::RobotCheck));
  QVERIFY(check != nullptr);
  // The objects come from the backend, by name.
  QCOMPARE(check->unseenBox()->count(), 3);
  QCOMPARE(check->unseenBox()->itemData(2).toString(), QStringLiteral("rubber_ball"));
  wizard.show();
  QVERIFY(QTest::qWaitForWindowExposed(&wizard));
  // The check was asked for and nothing has answered yet.
  QVERIFY(check->checking());
  QVERIFY(!check->isComplete());
  QVERIFY(backend.step());
  QVERIFY(check->isComplete());
  QVERIFY(!wizard.button(QWizard::NextButton)->isHidden());

  QTest::mouseClick(wizard.button(QWizard::NextButton), Qt::LeftButton);
  auto* babbling = qobject_cast<BabblingPage*>(wizard.currentPage());
  QVERIFY(babbling != nullptr);
  QCOMPARE(babbling->state(), StagePage::State::Running);
  QVERIFY(backend.busy());
  QVERIFY(backend.step());  // 1 of 3
  QCOMPARE(babbling->progressBar()->maximum(), 3);
  QCOMPARE(babbling->progressBar()->value(), 1);
  QTest::mouseClick(babbling->cancelButton(), Qt::LeftButton);
  QCOMPARE(babbling->state(), StagePage::State::Cancelling);
  QVERIFY(backend.step());
  QCOMPARE(babbling->state(), StagePage::State::Cancelled);
  QVERIFY(!backend.busy());
  QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());

  QTest::mouseClick(babbling->runButton(), Qt::LeftButton);
  QCOMPARE(babbling->state(), StagePage::State::Running);
  while (backend.step()) {
  }
  QCOMPARE(babbling->state(), StagePage::State::Done);
  QVERIFY(babbling->statusText().contains(QStringLiteral("200000")));
  QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
  QCOMPARE(backend.accepts, 0);
}

QTEST_MAIN(TstWizardFakeBackend)
#include "tst_wizard_fake_backend.moc"
