// The Export dialog over a fake backend paced by the test: only validated mappings of the
// condition's kind are offered, a refusal is shown and keeps the settings page, the summary comes
// before anything starts, progress moves with the backend, Cancel asks the backend to stop, and
// the result page says what was written and skipped. SEEDUMI_SCREENSHOT_DIR: the docs' pictures.
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QtTest>

#include "core/errors.hpp"
#include "widgets/export/export_dialog.hpp"

using namespace seedumi;

namespace {

class FakeExportBackend final : public ExportBackend {
 public:
  std::vector<ExportMappingChoice> mappings(ExportCondition condition) const override {
    if (condition == ExportCondition::PPlus)
      return {{"map-20261219T101500-100-0000aaaa", "p_plus",
               "held-out P+ free 0.0101 rad, contact 0.0103 rad"}};
    if (condition == ExportCondition::PMinus)
      return {{"map-20261219T090000-200-0000bbbb", "p_minus", "fitted on babbling"}};
    return {};
  }
  ExportSummary summarize(const ExportRequest& r) override {
    last = r;
    if (r.condition == ExportCondition::T)
      throw ConfigError("export: no teleoperation episodes match the selection (condition T)");
    return {12, 12 * 240, 12 * 8.0, 12ULL * 240 * 3100, {"ep-x: no fisheye stream"}};
  }
  bool start(const ExportRequest& r, ProgressFn p, FinishedFn f) override {
    if (busy_) return false;
    last = r;
    progress = std::move(p);
    finished = std::move(f);
    busy_ = true;
    return true;
  }
  void cancel() override { cancel_asked = true; }
  bool busy() const override { return busy_; }

  // The test's pace: one progress report, then the end.
  void report(std::size_t episode, std::size_t frames) {
    progress({episode, 12, frames, 12 * 240, 35.0});
  }
  void finish(ExportOutcome outcome) {
    busy_ = false;
    ExportResult r;
    r.outcome = outcome;
    r.path = last.out;
    r.episodes = 12;
    r.frames = 12 * 240;
    r.bytes = 8'900'000;
    r.skipped = {"ep-x: no fisheye stream"};
    finished(r);
  }

  ExportRequest last;
  bool cancel_asked = false;
  ProgressFn progress;
  FinishedFn finished;

 private:
  bool busy_ = false;
};

void shot(QWidget& w, const char* name) {
  if (!qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR")) return;
  QVERIFY(w.grab().save(qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR") + "/" + name));
}

}  // namespace

class TstExportDialog : public QObject {
  Q_OBJECT
 private slots:
  void settingsSummaryProgressResult();
  void cancelAsksTheBackendAndShowsNothingWritten();
  void actJpegOnlyForAct();
};

void TstExportDialog::settingsSummaryProgressResult() {
  FakeExportBackend backend;
  ExportDialog dialog(backend, {"ep-a", "ep-b"});
  dialog.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dialog));
  // P+ first: one validated p_plus mapping, with its figures.
  QCOMPARE(dialog.mappingBox()->count(), 1);
  QVERIFY(dialog.mappingBox()->itemText(0).contains("contact 0.0103"));
  dialog.conditionBox()->setCurrentIndex(dialog.conditionBox()->findData(int(ExportCondition::T)));
  QVERIFY(!dialog.mappingBox()->isEnabled());
  // No destination: refused before asking the backend.
  QVERIFY(!dialog.showSummary());
  QVERIFY(dialog.messageLabel()->text().contains("destination"));
  dialog.destinationEdit()->setText("/data/datasets/spray_pplus");
  // The backend's refusal is shown, the settings stay.
  QVERIFY(!dialog.showSummary());
  QVERIFY(dialog.messageLabel()->text().contains("no teleoperation episodes"));
  QCOMPARE(dialog.page(), ExportDialog::Page::Settings);
  dialog.conditionBox()->setCurrentIndex(
      dialog.conditionBox()->findData(int(ExportCondition::PPlus)));
  dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData(int(ExportFormat::LeRobot)));
  shot(dialog, "studio-export-settings.png");
  QVERIFY(dialog.showSummary());
  QCOMPARE(dialog.page(), ExportDialog::Page::Summary);
  QCOMPARE(backend.last.uids, (std::vector<std::string>{"ep-a", "ep-b"}));
  QCOMPARE(backend.last.mapping_uid, std::string("map-20261219T101500-100-0000aaaa"));
  QCOMPARE(backend.last.sample.image_width, 224);
  QVERIFY(dialog.summaryLabel()->text().contains("12 episodes, 2880 frames"));
  QVERIFY(dialog.summaryLabel()->text().contains("ep-x: no fisheye stream"));
  shot(dialog, "studio-export-summary.png");
  QVERIFY(dialog.startExport());
  QCOMPARE(dialog.page(), ExportDialog::Page::Progress);
  backend.report(5, 1300);
  QCOMPARE(dialog.progressBar()->maximum(), 2880);
  QCOMPARE(dialog.progressBar()->value(), 1300);
  shot(dialog, "studio-export-progress.png");
  backend.finish(ExportOutcome::Written);
  QCOMPARE(dialog.page(), ExportDialog::Page::Result);
  QVERIFY(dialog.resultLabel()->text().contains("Written"));
  QVERIFY(dialog.resultLabel()->text().contains("2880 frames"));
  QVERIFY(dialog.resultLabel()->text().contains("ep-x"));
  shot(dialog, "studio-export-result.png");
}

// act-plus-plus's JPEG storage is offered with the ACT format only, and reaches the request.
void TstExportDialog::actJpegOnlyForAct() {
  FakeExportBackend backend;
  ExportDialog dialog(backend, {"ep-a"});
  dialog.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dialog));
  dialog.destinationEdit()->setText("/data/datasets/spray_act");
  dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData(int(ExportFormat::LeRobot)));
  QVERIFY(!dialog.actImagesBox()->isVisible());
  dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData(int(ExportFormat::Act)));
  QVERIFY(dialog.actImagesBox()->isVisible());
  QCOMPARE(int(dialog.request().act_images), int(ActImageStorage::Raw));
  dialog.actImagesBox()->setCurrentIndex(
      dialog.actImagesBox()->findData(int(ActImageStorage::Jpeg)));
  shot(dialog, "studio-export-act-jpeg.png");
  QVERIFY(dialog.showSummary());
  QCOMPARE(backend.last.format, ExportFormat::Act);
  QCOMPARE(int(backend.last.act_images), int(ActImageStorage::Jpeg));
  // Another format: the hidden choice does not leak into its request.
  dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData(int(ExportFormat::Zarr)));
  QVERIFY(!dialog.actImagesBox()->isVisibleTo(&dialog));
  QCOMPARE(int(dialog.request().act_images), int(ActImageStorage::Raw));
}

void TstExportDialog::cancelAsksTheBackendAndShowsNothingWritten() {
  FakeExportBackend backend;
  ExportDialog dialog(backend, {});
  dialog.destinationEdit()->setText("/tmp/ds");
  QVERIFY(dialog.showSummary());
  QVERIFY(dialog.startExport());
  QVERIFY(!dialog.startExport());  // one at a time
  dialog.cancelExport();
  QVERIFY(backend.cancel_asked);
  backend.finish(ExportOutcome::Cancelled);
  QVERIFY(dialog.resultLabel()->text().contains("nothing was written"));
}

QTEST_MAIN(TstExportDialog)
#include "tst_export_dialog.moc"
