// The Evaluation panel in operator mode over the fake backend: the operator's prompt names the
// cell and the rollout, Start rollout / Stop / Success / Failure show at their steps and answer
// the backend, Pause at a prompt answers Pause, and an unavailable live rig disables the mode
// with the reason. SEEDUMI_SCREENSHOT_DIR: the docs' picture of the dock at the prompt.
#include <QCheckBox>
#include <QLabel>
#include <QPushButton>
#include <QtTest>

#include "tests/widgets/eval/fake_eval_backend.hpp"
#include "widgets/eval/eval_panel.hpp"

using namespace seedumi;
using seedumi::test::FakeEvalBackend;

namespace {

constexpr const char* kCampaign = R"({"name": "table1-robot", "tasks": ["ball_throwing"],
  "backbones": ["act"], "conditions": [{"condition": "T"}], "rollouts_per_cell": 2,
  "duration_s": 20,
  "cells": [{"task": "ball_throwing", "backbone": "act", "condition": "T",
             "policy": "ws://127.0.0.1:8000"}]})";

OperatorPrompt prompt(OperatorPrompt::Step step, int rollout) {
  OperatorPrompt p;
  p.step = step;
  p.cell = "ball_throwing / act / T";
  p.rollout = rollout;
  p.of = 2;
  if (step == OperatorPrompt::Step::AwaitLabel) {
    p.episode_uid = "ep-1";
    p.end = "stopped by the operator";
  }
  return p;
}

}  // namespace

class TstEvalPanelOperator : public QObject {
  Q_OBJECT
 private slots:
  void promptsAndButtonsFollowTheRun();
  void anUnavailableRigDisablesTheModeWithTheReason();
};

void TstEvalPanelOperator::promptsAndButtonsFollowTheRun() {
  FakeEvalBackend backend;
  backend.define(kCampaign, "/tmp");
  EvalPanel panel(backend);
  panel.resize(1000, 640);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QVERIFY(panel.selectCampaign("table1-robot"));
  QVERIFY(panel.operatorBox()->isEnabled());
  panel.operatorBox()->setChecked(true);
  QVERIFY(panel.run());
  QVERIFY(backend.operator_mode);

  backend.prompt(prompt(OperatorPrompt::Step::AwaitStart, 1));
  QVERIFY2(panel.promptLabel()->text().contains("Reset the scene for ball_throwing / act / T, "
                                                "rollout 1 of 2"),
           qPrintable(panel.promptLabel()->text()));
  QVERIFY(panel.startRolloutButton()->isVisible());
  QVERIFY(!panel.successButton()->isVisible());
  QVERIFY(!panel.stopRolloutButton()->isVisible());
  if (qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR"))
    QVERIFY(panel.grab().save(qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR") +
                              "/studio-evaluation-operator.png"));
  QTest::mouseClick(panel.startRolloutButton(), Qt::LeftButton);

  backend.prompt(prompt(OperatorPrompt::Step::Running, 1));
  QVERIFY(panel.stopRolloutButton()->isVisible());
  QVERIFY(!panel.startRolloutButton()->isVisible());
  QTest::mouseClick(panel.stopRolloutButton(), Qt::LeftButton);

  backend.file(0, std::nullopt, "stopped by the operator");
  backend.prompt(prompt(OperatorPrompt::Step::AwaitLabel, 1));
  QVERIFY2(panel.promptLabel()->text().contains("ep-1 ended stopped by the operator"),
           qPrintable(panel.promptLabel()->text()));
  QVERIFY(panel.successButton()->isVisible());
  QVERIFY(panel.failureButton()->isVisible());
  QTest::mouseClick(panel.successButton(), Qt::LeftButton);

  backend.prompt(prompt(OperatorPrompt::Step::AwaitStart, 2));
  QVERIFY(panel.promptLabel()->text().contains("rollout 2 of 2"));
  panel.pause();  // at a prompt: the answer is Pause, not a cancel
  QVERIFY(!backend.pause_asked);
  const std::vector<OperatorAnswer> want = {OperatorAnswer::Start, OperatorAnswer::Stop,
                                            OperatorAnswer::Success, OperatorAnswer::Pause};
  QVERIFY(backend.answers == want);
  backend.finish("Paused by the operator (at the start prompt): 1 of 2 rollouts done");
  QVERIFY(!panel.promptLabel()->isVisible());
  QVERIFY(panel.messageLabel()->text().contains("Paused by the operator"));
  QVERIFY(panel.runButton()->isEnabled());
}

void TstEvalPanelOperator::anUnavailableRigDisablesTheModeWithTheReason() {
  FakeEvalBackend backend;
  backend.unavailable = "the studio's rig has no robot arm";
  EvalPanel panel(backend);
  QVERIFY(!panel.operatorBox()->isEnabled());
  QCOMPARE(panel.operatorBox()->toolTip(), QString("the studio's rig has no robot arm"));
}

QTEST_MAIN(TstEvalPanelOperator)
#include "tst_eval_panel_operator.moc"
