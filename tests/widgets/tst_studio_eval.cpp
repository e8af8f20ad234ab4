// The Evaluation dock over the studio's real backend: a demo collected with `seedumi collect`,
// a campaign of one sim task x one backbone x one condition (the demo replayed through the sim's
// debug inverse) defined from the panel's JSON path, run on the worker thread until the matrix
// is full, every rollout labelled by the task's detector in the catalog, and the report's three
// files written. SEEDUMI_SCREENSHOT_DIR: the docs' picture of the dock.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QProcess>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>

#include "app/studio/studio_eval_backend.hpp"
#include "core/catalog/catalog.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/eval/eval_panel.hpp"

using namespace seedumi;

class TstStudioEval : public QObject {
  Q_OBJECT

 private slots:
  void aCampaignRunsToTheEndLabelledByTheDetector() {
    QTemporaryDir data;
    QVERIFY(data.isValid());
    QProcess cli;
    cli.start(QStringLiteral(SEEDUMI_CLI),
              {QStringLiteral("--data"), data.path(), QStringLiteral("--json"),
               QStringLiteral("collect"), QStringLiteral("--task"), QStringLiteral("ball"),
               QStringLiteral("--method"), QStringLiteral("human"), QStringLiteral("--episodes"),
               QStringLiteral("1")});  // with its fisheye: the replay's sample grid
    QVERIFY(cli.waitForFinished(300000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    const QJsonObject collected = QJsonDocument::fromJson(cli.readAllStandardOutput()).object();
    const QString demo = collected[QStringLiteral("results")]
                             .toArray()
                             .at(0)
                             .toObject()[QStringLiteral("uid")]
                             .toString();
    QVERIFY(!demo.isEmpty());

    const DataRoot root = DataRoot::resolve(data.path().toStdString());
    Catalog catalog(root.catalog_path());
    studio::StudioEvalBackend backend(root, catalog);
    EvalPanel panel(backend);
    panel.resize(1000, 640);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    const QString file = data.filePath(QStringLiteral("campaign.json"));
    {
      QFile f(file);
      QVERIFY(f.open(QIODevice::WriteOnly));
      // 2 s of the ball task: the replayed demo has only grasped by then, so the detector says
      // failure; the point is that it, not a person, labels each rollout.
      f.write(QStringLiteral(R"({"name": "studio-check", "tasks": ["ball"], "backbones": ["replay"],
        "conditions": [{"condition": "P+", "mapping": "sim-ideal-debug"}],
        "rollouts_per_cell": 2, "seed": 1, "duration_s": 2.0,
        "cells": [{"task": "ball", "backbone": "replay", "condition": "P+",
                   "policy": "replay:%1"}]})")
                  .arg(demo)
                  .toUtf8());
    }
    QVERIFY2(panel.defineFromFile(file), qPrintable(panel.messageLabel()->text()));
    QCOMPARE(panel.selectedCampaign(), std::string("studio-check"));
    QVERIFY(panel.run());
    QVERIFY(backend.busy());
    QTRY_VERIFY_WITH_TIMEOUT(!backend.busy(), 300000);
    QVERIFY2(panel.messageLabel()->text().contains("complete"),
             qPrintable(panel.messageLabel()->text()));
    QVERIFY(panel.statusLabel()->text().contains("2 of 2 rollouts"));
    QCOMPARE(panel.rolloutsTable()->rowCount(), 2);
    const CampaignState state = backend.state("studio-check");
    QCOMPARE(state.counted(), 2);
    for (const RolloutOutcome& r : state.cells.at(0).rollouts) {
      const auto row = catalog.get_episode(r.episode_uid);
      QVERIFY(row.has_value());
      QCOMPARE(row->kind, EpisodeKind::Rollout);
      QVERIFY(row->success.has_value());  // the detector's label, read back from the catalog
      QVERIFY(row->notes.find("ball_in_basket") != std::string::npos);
    }
    QVERIFY(panel.matrixTable()->item(0, 0)->text().contains("2/2 done"));
    if (qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR"))
      QVERIFY(panel.grab().save(qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR") +
                                "/studio-evaluation-run.png"));

    const QString out = data.filePath(QStringLiteral("report"));
    QVERIFY(panel.writeReport(out));
    for (const char* name : {"report.md", "report.csv", "report.png"})
      QVERIFY2(QFile::exists(out + "/" + name), name);
  }
};

QTEST_MAIN(TstStudioEval)
#include "tst_studio_eval.moc"
