// The Evaluation panel over a fake backend that keeps campaigns the way the catalog does (core's
// parser checks every definition) and files rollouts when the test says: the form's definition
// is refused with the bad cell named, then stored; the matrix fills in as rollouts are filed and
// labelled, with Wilson intervals and the lift; pause and resume go through the backend; a report
// is asked for. SEEDUMI_SCREENSHOT_DIR: the docs' picture.
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QtTest>

#include "core/errors.hpp"
#include "tests/widgets/eval/fake_eval_backend.hpp"
#include "widgets/eval/campaign_dialog.hpp"
#include "widgets/eval/eval_matrix.hpp"
#include "widgets/eval/eval_panel.hpp"

using namespace seedumi;
using seedumi::test::FakeEvalBackend;

namespace {

void shot(QWidget& w, const char* name) {
  if (!qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR")) return;
  QVERIFY(w.grab().save(qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR") + "/" + name));
}

}  // namespace

class TstEvalPanel : public QObject {
  Q_OBJECT
 private slots:
  void defineRunPauseResumeAndReport();
  void wilsonCellTextAndColours();
};

void TstEvalPanel::defineRunPauseResumeAndReport() {
  FakeEvalBackend backend;
  EvalPanel panel(backend);
  panel.resize(1000, 700);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QVERIFY(!panel.runButton()->isEnabled());

  // The form: 2 tasks x 1 backbone x 2 conditions (P- and P+), 3 rollouts per cell.
  CampaignDialog* form = panel.openDefinition();
  form->nameEdit()->setText("table1-sim");
  form->taskBox("wipe")->setChecked(false);
  form->conditionBox(ExportCondition::T)->setChecked(false);
  form->rolloutsSpin()->setValue(3);
  QCOMPARE(form->cellsTable()->rowCount(), 4);
  QVERIFY(form->setCellPolicy("spray", "act", ExportCondition::PMinus, "replay:ep-demo-1"));
  QVERIFY(form->setCellPolicy("spray", "act", ExportCondition::PPlus, "replay:ep-demo-2"));
  QVERIFY(form->setCellPolicy("ball", "act", ExportCondition::PMinus, "replay:ep-demo-3"));
  // One cell without a policy: core's parser names it, the form stays open.
  QVERIFY(!form->submit());
  QVERIFY2(form->messageLabel()->text().contains("ball"), qPrintable(form->messageLabel()->text()));
  QVERIFY(form->setCellPolicy("ball", "act", ExportCondition::PPlus, "replay:ep-demo-4"));
  QVERIFY(form->submit());
  QVERIFY(backend.last_json.find("\"map-pplus-1\"") != std::string::npos);
  QCOMPARE(panel.selectedCampaign(), std::string("table1-sim"));
  QCOMPARE(panel.matrixTable()->rowCount(), 3);     // spray, ball, mean
  QCOMPARE(panel.matrixTable()->columnCount(), 3);  // act·P-, act·P+, task mean
  QVERIFY(panel.statusLabel()->text().contains("0 of 12 rollouts"));

  QVERIFY(panel.run());
  QCOMPARE(backend.running, std::string("table1-sim"));
  QVERIFY(!panel.runButton()->isEnabled());
  QVERIFY(panel.pauseButton()->isEnabled());
  backend.file(0, false);  // spray / act / P-
  backend.file(1, true);   // spray / act / P+
  backend.file(1, true);
  backend.file(1, std::nullopt);               // not labelled yet: shown apart, never a failure
  backend.file(1, std::nullopt, "cancelled");  // does not count: redone on resume
  QVERIFY(panel.statusLabel()->text().startsWith("Running"));
  QVERIFY(panel.statusLabel()->text().contains("4 of 12 rollouts"));
  const QString pplus = panel.matrixTable()->item(0, 1)->text();
  QVERIFY2(pplus.contains("1.00"), qPrintable(pplus));
  QVERIFY2(pplus.contains("2/2 succeeded"), qPrintable(pplus));
  QVERIFY2(pplus.contains("1 unlabelled"), qPrintable(pplus));
  QVERIFY(panel.matrixTable()->item(0, 0)->text().contains("0.00"));
  QVERIFY2(panel.liftLabel()->text().contains("spray/act +1.00"),
           qPrintable(panel.liftLabel()->text()));
  QCOMPARE(panel.rolloutsTable()->rowCount(), 5);
  QCOMPARE(panel.rolloutsTable()->item(0, 3)->text(), QString("no (redone)"));

  panel.pause();
  QVERIFY(backend.pause_asked);
  backend.finish("paused: stopped after the rollout in progress");
  QVERIFY(panel.messageLabel()->text().contains("paused"));
  QVERIFY(panel.statusLabel()->text().startsWith("Paused"));
  QVERIFY(panel.runButton()->isEnabled());
  // Resume: the same campaign again, continuing where the catalog says it is.
  QVERIFY(panel.run());
  backend.file(2, true);
  backend.file(3, false);
  shot(panel, "studio-evaluation.png");
  backend.finish("");
  QVERIFY(panel.messageLabel()->text().contains("complete"));

  QVERIFY(panel.writeReport("/tmp/eval-report"));
  QCOMPARE(backend.report_asked, std::string("table1-sim"));
  QVERIFY(panel.messageLabel()->text().contains("report.png"));
}

// Wilson 95 % for 17/20 is [0.640, 0.948] (hand-computed: centre (17 + 1.92) / 23.84).
void TstEvalPanel::wilsonCellTextAndColours() {
  CellResult c;
  c.planned = 20;
  c.done = 20;
  c.successes = 17;
  c.failures = 3;
  c.rate = 0.85;
  c.interval = wilson_interval(17, 20);
  const QString text = eval_cell_text(c);
  QVERIFY2(text.contains("0.85  [0.64, 0.95]"), qPrintable(text));
  QVERIFY2(text.contains("17/20 succeeded"), qPrintable(text));
  QVERIFY(eval_rate_color(1.0).green() > eval_rate_color(1.0).red());
  QVERIFY(eval_rate_color(0.0).red() > eval_rate_color(0.0).green());
  QCOMPARE(eval_rate_color(std::nullopt), QColor(225, 225, 225));
}

QTEST_MAIN(TstEvalPanel)
#include "tst_eval_panel.moc"
