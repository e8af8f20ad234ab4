// The Evaluation dock in operator mode over the studio's real backend and its own live sim rig:
// a teleoperation demo recorded with `seedumi teleop`, a campaign of one rollout of its replay;
// the prompt asks to reset the scene, Start rollout runs it on the rig (rebuilt with its robot
// driven externally), Success files the label, and the catalog holds it as the rollout's; an
// e-stop at a prompt disables the hand at once.
#include <QCheckBox>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>

#include "app/studio/studio_eval_backend.hpp"
#include "app/studio/studio_rig.hpp"
#include "core/catalog/catalog.hpp"
#include "core/eval/campaign_state.hpp"
#include "core/storage/data_root.hpp"
#include "drivers/rig/rig_factory.hpp"
#include "widgets/eval/eval_panel.hpp"

using namespace seedumi;

class TstStudioEvalOperator : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QVERIFY(data_.isValid());
    QProcess cli;
    cli.start(QStringLiteral(SEEDUMI_CLI),
              {QStringLiteral("--data"), data_.path(), QStringLiteral("--json"),
               QStringLiteral("teleop"), QStringLiteral("--debug-sim-ideal-mapping"),
               QStringLiteral("--record"), QStringLiteral("--duration-s"), QStringLiteral("3")});
    QVERIFY(cli.waitForFinished(120000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    demo_ = QJsonDocument::fromJson(cli.readAllStandardOutput())
                .object()[QStringLiteral("episode")]
                .toObject()[QStringLiteral("uid")]
                .toString()
                .toStdString();
    QVERIFY(!demo_.empty());
  }

  void aRolloutStartedAndLabelledInTheDockIsFiled() {
    QTemporaryDir& data = data_;
    const std::string demo = demo_;
    const DataRoot root = DataRoot::resolve(data.path().toStdString());
    Catalog catalog(root.catalog_path());
    studio::StudioRig rig("sim");
    rig.start();
    studio::StudioEvalBackend backend(root, catalog, &rig);
    QVERIFY2(backend.operator_unavailable().empty(), backend.operator_unavailable().c_str());
    EvalPanel panel(backend);
    panel.resize(1000, 640);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    const std::string campaign =
        "{\"name\": \"studio-live\", \"tasks\": [\"ball_throwing\"], "
        "\"backbones\": [\"replay\"], \"conditions\": [{\"condition\": \"T\"}], "
        "\"rollouts_per_cell\": 1, \"duration_s\": 1, \"cells\": [{\"task\": "
        "\"ball_throwing\", \"backbone\": \"replay\", \"condition\": \"T\", "
        "\"policy\": \"replay:" +
        demo + "\"}]}";
    QCOMPARE(backend.define(campaign, data.path().toStdString()), std::string("studio-live"));
    panel.refresh();
    QVERIFY(panel.selectCampaign("studio-live"));
    panel.operatorBox()->setChecked(true);
    QVERIFY(panel.run());
    QTRY_VERIFY2_WITH_TIMEOUT(panel.startRolloutButton()->isVisible(),
                              qPrintable(panel.messageLabel()->text()), 30000);
    QVERIFY(panel.promptLabel()->text().contains("Reset the scene for ball_throwing"));
    QTest::mouseClick(panel.startRolloutButton(), Qt::LeftButton);
    QTRY_VERIFY2_WITH_TIMEOUT(panel.successButton()->isVisible(),
                              qPrintable(panel.messageLabel()->text()), 60000);
    QVERIFY2(panel.promptLabel()->text().contains("ended completed"),
             qPrintable(panel.promptLabel()->text()));
    QTest::mouseClick(panel.successButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!backend.busy(), 30000);
    QVERIFY2(panel.messageLabel()->text().contains("complete"),
             qPrintable(panel.messageLabel()->text()));
    const CampaignState state = load_campaign_state(catalog, "studio-live");
    QCOMPARE(state.counted(), 1);
    QCOMPARE(state.cells.at(0).successes(), 1);
    const auto episode = catalog.get_episode(state.cells.at(0).rollouts.at(0).episode_uid);
    QVERIFY(episode.has_value());
    QVERIFY(episode->success.has_value() && *episode->success);
    rig.stop();
  }

  // F12 at the label prompt, after a rollout left the hand enabled: the hand is disabled at
  // once (not when the operator next answers) and the run ends e-stopped, the rollout unlabelled.
  void anEStopAtAPromptDisablesTheHandAtOnce() {
    const DataRoot root = DataRoot::resolve(data_.path().toStdString());
    Catalog catalog(root.catalog_path());
    studio::StudioRig rig("sim");
    rig.start();
    studio::StudioEvalBackend backend(root, catalog, &rig);
    EvalPanel panel(backend);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    const std::string campaign =
        "{\"name\": \"studio-estop\", \"tasks\": [\"ball_throwing\"], "
        "\"backbones\": [\"replay\"], \"conditions\": [{\"condition\": \"T\"}], "
        "\"rollouts_per_cell\": 2, \"duration_s\": 1, \"cells\": [{\"task\": "
        "\"ball_throwing\", \"backbone\": \"replay\", \"condition\": \"T\", "
        "\"policy\": \"replay:" +
        demo_ + "\"}]}";
    QCOMPARE(backend.define(campaign, data_.path().toStdString()), std::string("studio-estop"));
    panel.refresh();
    QVERIFY(panel.selectCampaign("studio-estop"));
    panel.operatorBox()->setChecked(true);
    QVERIFY(panel.run());
    QTRY_VERIFY_WITH_TIMEOUT(panel.startRolloutButton()->isVisible(), 30000);
    QTest::mouseClick(panel.startRolloutButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(panel.successButton()->isVisible(), 60000);
    QVERIFY(rig.devices()->hand()->enabled());   // the rollout armed it and it holds
    rig.estop_rollout();                         // what the studio's F12 calls
    QVERIFY(!rig.devices()->hand()->enabled());  // at once, no answer needed
    QTRY_VERIFY_WITH_TIMEOUT(!backend.busy(), 30000);
    QVERIFY2(panel.messageLabel()->text().contains("e-stop"),
             qPrintable(panel.messageLabel()->text()));
    const CampaignState state = load_campaign_state(catalog, "studio-estop");
    QCOMPARE(state.cells.at(0).successes(), 0);
    rig.stop();
  }

 private:
  QTemporaryDir data_;
  std::string demo_;
};

QTEST_MAIN(TstStudioEvalOperator)
#include "tst_studio_eval_operator.moc"
