// The calibration wizard end to end at tiny scale on the sim rig: every page
// runs its stage on the worker, one more fine-tuning round, the report with its
// validation verdict, accept -> the P+ artifact is written under
// mappings/<uid>/, loads as a mapping model, and the catalog has it as the
// rig's active mapping when it passed validation, or stored as rejected (and
// nothing active) when it failed.
#include <fstream>
#include <set>

#include <QLabel>
#include <QRadioButton>
#include <QTableWidget>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/studio/catalog_mapping_registry.hpp"
#include "app/studio/studio_calibration_backend.hpp"
#include "core/calibration/mapping_verdict.hpp"
#include "core/catalog/catalog.hpp"
#include "core/episode/episode_header.hpp"
#include "core/learn/mapping_model.hpp"
#include "tests/widgets/mapping/wizard_test_util.hpp"
#include "widgets/mapping/calibration_plots.hpp"
#include "widgets/mapping/mapping_panel.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

class TstWizardAccept : public QObject {
  Q_OBJECT
 private slots:
  void endToEndAccept();
};

void TstWizardAccept::endToEndAccept() {
  const fs::path root = test::fresh_root("accept");
  Catalog catalog(root / "catalog.sqlite");
  CatalogMappingRegistry registry(catalog, root);
  studio::StudioCalibrationBackend backend(DataRoot(root), catalog, "sim");
  CalibrationWizard wizard(backend);
  test::choose_tiny(wizard);
  wizard.show();
  QVERIFY(QTest::qWaitForWindowExposed(&wizard));
  test::wait_robot_check(wizard);

  // Robot check: the guard armed and moved the sim hand within its step bound.
  auto* check = qobject_cast<RobotCheckPage*>(wizard.currentPage());
  QVERIFY(check != nullptr);
  QVERIFY2(check->result().ok, check->result().problem.c_str());
  QVERIFY(check->result().ticks_sent > 0);
  QVERIFY(check->result().max_step_rad <= check->result().step_bound_rad + 1e-9);

  test::press_next(wizard);
  auto* babbling = qobject_cast<BabblingPage*>(wizard.currentPage());
  QVERIFY(babbling != nullptr);
  test::wait_done(babbling);
  QVERIFY(babbling->traces()->points() > 100);  // one per second of babbling
  QCOMPARE(babbling->progressBar()->value(), babbling->progressBar()->maximum());
  QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());

  test::press_next(wizard);
  auto* fit = qobject_cast<FitPage*>(wizard.currentPage());
  test::wait_done(fit);
  QVERIFY(!fit->lossPlot()->series().empty());
  QCOMPARE(fit->lossPlot()->series().back().values.size(),
           calibration_options(CalibrationScale::Tiny).f_epochs);

  test::press_next(wizard);
  auto* replay = qobject_cast<ReplayPage*>(wizard.currentPage());
  test::wait_done(replay);
  QTableWidget* objects = replay->objectTable();
  QCOMPARE(objects->rowCount(), int(backend.calibration_objects().size()));
  for (int row = 0; row < objects->rowCount(); ++row) {
    // 1 training + 1 validation + 1 test grasp (disjoint seed ranges)
    QCOMPARE(objects->item(row, 2)->text(), QStringLiteral("3 / 3"));
    QCOMPARE(objects->item(row, 3)->text(), QStringLiteral("1 / 1"));
  }

  test::press_next(wizard);
  auto* finetune = qobject_cast<FineTunePage*>(wizard.currentPage());
  QVERIFY(finetune != nullptr);
  QVERIFY(finetune->isComplete());  // round 1 ran with the replay page
  QCOMPARE(finetune->finetunePlot()->series().size(), std::size_t(1));
  QTest::mouseClick(finetune->moreButton(), Qt::LeftButton);
  QCOMPARE(finetune->state(), StagePage::State::Running);
  test::wait_done(finetune);
  QCOMPARE(wizard.backend().rounds_done(), std::size_t(2));
  QCOMPARE(finetune->finetunePlot()->series().size(), std::size_t(2));
  QCOMPARE(finetune->forwardPlot()->series().size(), std::size_t(2));

  test::press_next(wizard);
  auto* report = qobject_cast<ReportPage*>(wizard.currentPage());
  QVERIFY(report != nullptr);
  test::wait_done(report);
  QVERIFY(!report->isComplete());  // accept or reject first
  QVERIFY(report->heatmap()->maxValue() > 0.0);
  QCOMPARE(report->objectTable()->rowCount(), int(backend.calibration_objects().size()));
  if (qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR")) {
    const QString dir = qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR");
    QVERIFY(wizard.grab().save(dir + "/studio-wizard-report.png"));
  }
  // The page shows the verdict the CLI would record, before the choice.
  const MappingVerdict verdict = judge_report(wizard.backend().report());
  QVERIFY2(report->summaryLabel()->text().contains(verdict.passed() ? "Validation: passed"
                                                                    : "Validation FAILED"),
           qPrintable(report->summaryLabel()->text()));
  QTest::mouseClick(report->acceptButton(), Qt::LeftButton);
  QVERIFY(report->isComplete());
  QTest::mouseClick(wizard.button(QWizard::FinishButton), Qt::LeftButton);

  const std::string uid = verdict.passed() ? wizard.acceptedUid() : wizard.storedRejectedUid();
  QVERIFY(uid.rfind("map-", 0) == 0);
  const fs::path folder = root / "mappings" / uid;
  QVERIFY(fs::exists(folder / learn::kModelFileName));
  QVERIFY(fs::exists(folder / learn::kMetadataFileName));
  QVERIFY(fs::exists(folder / kReportFileName));
  QVERIFY(fs::exists(folder / kPolynomialFileName));
  const learn::MappingModel model = learn::MappingModel::load(
      folder, {wuji_joint_names(), calibration_options(CalibrationScale::Tiny).history_length});
  QCOMPARE(model.output_size(), kJointCount);
  // A fresh catalog connection sees what the wizard recorded, with the report's metrics.
  Catalog reread(root / "catalog.sqlite");
  const auto row = reread.get_mapping(uid);
  QVERIFY(row.has_value());
  QCOMPARE(row->validation, verdict.validation);
  QCOMPARE(row->relative_path, "mappings/" + uid);
  const auto metrics = nlohmann::json::parse(row->metrics_json);
  QVERIFY(metrics["mappings"]["p_plus"]["contact_rmse_rad"].get<double>() > 0.0);
  QCOMPARE(metrics["scale"].get<std::string>(), std::string("tiny"));
  QCOMPARE(metrics["rounds"].size(), std::size_t(2));
  // The wizard ran the catalog pipeline `calibrate all` runs: its babbling run, the sim
  // operator's demos and every replay are episodes of the studio's catalog, and its models in
  // progress are no catalog mappings.
  auto complete = [&reread](EpisodeKind kind) {
    EpisodeFilter f;
    f.kind = kind;
    f.status = EpisodeStatus::Complete;
    return reread.count_episodes(f);
  };
  QCOMPARE(complete(EpisodeKind::Babbling), std::size_t(1));
  QCOMPARE(complete(EpisodeKind::HumanDemo), std::size_t(15));  // 5 objects x (1 + 1 + 1)
  // Round 1: 5 training replays; round 2: 5 validation ones of round 1's P+ and 5 training
  // ones; the report: 5 validation and 5 test ones each of P-, P+, the polynomial and the three
  // baselines (robot unit's inverse, P- + free-space offset, paired polynomial).
  QCOMPARE(complete(EpisodeKind::RobotReplay), std::size_t(75));
  for (const std::string& replay : wizard.backend().report().replay_uids)
    QVERIFY(reread.source_of(replay).has_value());
  QCOMPARE(reread.mappings("sim").size(), std::size_t(1));
  if (verdict.passed()) {
    QCOMPARE(wizard.decision(), CalibrationDecision::Accepted);
    QCOMPARE(wizard.acceptedFolder(), folder);
    QCOMPARE(registry.active("sim")->uid, uid);
    QCOMPARE(reread.active_mapping("sim")->uid, uid);
  } else {
    qInfo("tiny-scale P+ failed validation (%s): stored as rejected", verdict.why.c_str());
    QCOMPARE(wizard.decision(), CalibrationDecision::Rejected);
    QVERIFY(wizard.acceptedUid().empty());
    QCOMPARE(row->status, MappingStatus::Rejected);
    QCOMPARE(row->notes, verdict.why);
    QVERIFY(!reread.active_mapping("sim").has_value());
  }

  // `seedumi calibrate all --save` stores the same report through the same writer: the two
  // folders hold the same files, and report.json the same provenance keys.
  const fs::path cli_root = root / "cli";
  fs::create_directories(cli_root);
  Catalog cli_catalog(cli_root / "catalog.sqlite");
  const StoredCalibration cli =
      store_calibration(DataRoot(cli_root), cli_catalog, "sim", wizard.backend().report(),
                        CalibrationScale::Tiny, MappingOrigin::CalibrateAll);
  auto files_of = [](const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
  };
  auto keys_of = [](const fs::path& dir) {
    std::ifstream in(dir / kReportFileName);
    const nlohmann::json report = nlohmann::json::parse(in);
    std::set<std::string> keys;
    for (const auto& [k, v] : report.items()) keys.insert(k);
    return keys;
  };
  QVERIFY(files_of(folder) == files_of(cli.folder));
  QVERIFY(keys_of(folder) == keys_of(cli.folder));
  QCOMPARE(keys_of(folder).size(), kMappingProvenanceKeys.size());
  {
    std::ifstream in(folder / kReportFileName);
    QCOMPARE(nlohmann::json::parse(in)["made_by"].get<std::string>(), std::string("studio wizard"));
  }

  // The Mapping panel over the same registry lists it, active or rejected.
  MappingPanel panel(registry, "sim", nullptr, nullptr);
  panel.resize(640, 560);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QCOMPARE(panel.historyTable()->rowCount(), 1);
  QCOMPARE(panel.historyTable()->item(0, 1)->text(),
           verdict.passed() ? QStringLiteral("active") : QStringLiteral("rejected"));
  if (verdict.passed()) {
    QVERIFY(panel.activeLabel()->text().contains(QString::fromStdString(uid)));
    QCOMPARE(
        panel.metricsTable()->item(1, 2)->text(),
        QString::number(metrics["mappings"]["p_plus"]["contact_rmse_rad"].get<double>(), 'f', 4));
  }
  if (qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR")) {
    QVERIFY(
        panel.grab().save(qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR") + "/studio-mapping.png"));
  }
}

QTEST_MAIN(TstWizardAccept)
#include "tst_wizard_accept.moc"
