#pragma once
// Driving the calibration wizard the way an engineer does: pick the scale,
// press Next, wait for each stage's worker, press buttons.
#include <filesystem>
#include <string>

#include <QAbstractButton>
#include <QComboBox>
#include <QProgressBar>
#include <QPushButton>
#include <QTest>

#include "widgets/mapping/calibration_pages.hpp"
#include "widgets/mapping/calibration_report_page.hpp"
#include "widgets/mapping/calibration_wizard.hpp"

namespace seedumi::test {

// Tiny scale is ~20-40 s for the whole run on an idle machine; the CI box is shared.
inline constexpr int kStageTimeoutMs = 240000;

inline std::filesystem::path fresh_root(const std::string& name) {
  const auto dir = std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / ("mapping_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void choose_tiny(CalibrationWizard& wizard) {
  auto* page = qobject_cast<RobotCheckPage*>(wizard.page(CalibrationWizard::RobotCheck));
  QVERIFY(page != nullptr);
  page->scaleBox()->setCurrentIndex(page->scaleBox()->findData(int(CalibrationScale::Tiny)));
  QCOMPARE(wizard.scale(), CalibrationScale::Tiny);
}

// The robot check runs off the GUI thread: wait for its result.
inline void wait_robot_check(CalibrationWizard& wizard) {
  auto* page = qobject_cast<RobotCheckPage*>(wizard.page(CalibrationWizard::RobotCheck));
  QVERIFY(page != nullptr);
  QTRY_VERIFY_WITH_TIMEOUT(!page->checking() && page->isComplete(), kStageTimeoutMs);
}

inline void press_next(CalibrationWizard& wizard) {
  QAbstractButton* next = wizard.button(QWizard::NextButton);
  QVERIFY(next->isEnabled());
  QTest::mouseClick(next, Qt::LeftButton);
}

inline void wait_done(StagePage* page) {
  QVERIFY(page != nullptr);
  QTRY_VERIFY_WITH_TIMEOUT(
      page->state() == StagePage::State::Done || page->state() == StagePage::State::Failed,
      kStageTimeoutMs);
  QVERIFY2(page->state() == StagePage::State::Done, qPrintable(page->statusText()));
}

}  // namespace seedumi::test
