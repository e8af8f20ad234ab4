// The catalog-backed mapping registry (add / activate / reject, what a fresh
// catalog connection sees, refusals) and the Mapping panel over it: it lists
// the models, shows the active one's metrics and provenance, and "Make active"
// switches the rig back to an earlier model.
#include <fstream>

#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "app/studio/catalog_mapping_registry.hpp"
#include "core/catalog/catalog.hpp"
#include "core/catalog/catalog_types.hpp"
#include "core/errors.hpp"
#include "tests/widgets/mapping/wizard_test_util.hpp"
#include "widgets/mapping/calibration_plots.hpp"
#include "widgets/mapping/calibration_report_view.hpp"
#include "widgets/mapping/mapping_panel.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

std::string metrics(double p_plus_contact) {
  nlohmann::json j;
  j["scale"] = "tiny";
  j["mappings"]["p_plus"] = {
      {"free_rmse_rad", 0.01}, {"contact_rmse_rad", p_plus_contact}, {"all_rmse_rad", 0.02}};
  j["mappings"]["p_minus"] = {
      {"free_rmse_rad", 0.012}, {"contact_rmse_rad", 0.09}, {"all_rmse_rad", 0.03}};
  j["train_seeds"] = {1, 2, 3};
  j["options"] = {{"babbling_s", 200.0}, {"history_length_k", 4}};
  return j.dump();
}

MappingEntry entry(const fs::path& root, const std::string& uid, TimeNs created_ns) {
  MappingEntry e;
  e.uid = uid;
  e.rig = "sim";
  e.folder = root / "mappings" / uid;
  e.created_ns = created_ns;
  return e;
}

}  // namespace

class TstMappingPanel : public QObject {
  Q_OBJECT
 private slots:
  void uidsAreValidAndDistinct();
  void registryActivatesRetiresAndPersists();
  void registryRefusesBadRequests();
  void panelListsModelsAndSwitchesActive();
  void reportShowsAStoredModelsReport();
};

void TstMappingPanel::uidsAreValidAndDistinct() {
  const TimeNs t = TimeNs(1'797'000'000) * kNsPerSecond;  // 2026-12-13T...Z
  // Every mapping, from the wizard or the CLI, gets the catalog's uid (one writer).
  const std::string a = make_mapping_uid(t, 0x3fa2);
  QCOMPARE(a.size(), std::string("map-YYYYMMDDTHHMMSS-mmm-xxxxxxxx").size());
  QVERIFY(a.rfind("map-2026", 0) == 0);
  QVERIFY(a.substr(a.size() - 4) == "3fa2");
  QVERIFY(make_mapping_uid(t, 0x3fa3) != a);
}

void TstMappingPanel::registryActivatesRetiresAndPersists() {
  const fs::path root = test::fresh_root("registry");
  const fs::path db = root / "catalog.sqlite";
  {
    Catalog catalog(db);
    CatalogMappingRegistry r(catalog, root);
    QVERIFY(r.models().empty());
    r.activate("sim", "map-a", root / "mappings" / "map-a", metrics(0.05));
    QCOMPARE(r.active("sim")->uid, std::string("map-a"));
    r.activate("sim", "map-b", root / "mappings" / "map-b", metrics(0.04));
    QCOMPARE(r.active("sim")->uid, std::string("map-b"));
    QCOMPARE(r.find("map-a")->state, MappingState::Retired);
    MappingEntry c = entry(root, "map-c", realtime_now_ns() + 10);
    r.add(c);
    r.reject("map-c");
    QCOMPARE(r.find("map-c")->state, MappingState::Rejected);
    r.activate("other-rig", "map-d", root / "mappings" / "map-d", "{}");
    QCOMPARE(r.active("sim")->uid, std::string("map-b"));  // rigs are independent
  }
  Catalog catalog(db);
  CatalogMappingRegistry again(catalog, root);
  QCOMPARE(again.models("sim").size(), std::size_t(3));
  QCOMPARE(again.models().size(), std::size_t(4));
  QCOMPARE(again.models("sim").front().uid, std::string("map-c"));  // newest first
  QCOMPARE(again.active("sim")->uid, std::string("map-b"));
  QCOMPARE(again.active("sim")->folder.lexically_normal(),
           (root / "mappings" / "map-b").lexically_normal());
  QVERIFY(again.active("sim")->activated_ns.has_value());
  const auto m = nlohmann::json::parse(again.active("sim")->metrics_json);
  QCOMPARE(m["mappings"]["p_plus"]["contact_rmse_rad"].get<double>(), 0.04);
  // The catalog row itself: folders relative to the data root.
  QCOMPARE(catalog.active_mapping("sim")->relative_path, std::string("mappings/map-b"));
}

void TstMappingPanel::registryRefusesBadRequests() {
  const fs::path root = test::fresh_root("registry_refusals");
  Catalog catalog(root / "catalog.sqlite");
  CatalogMappingRegistry r(catalog, root);
  r.add(entry(root, "map-x", 1));
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.add(entry(root, "map-x", 2)));  // duplicate
  MappingEntry no_rig = entry(root, "map-y", 3);
  no_rig.rig.clear();
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.add(no_rig));
  MappingEntry active = entry(root, "map-z", 4);
  active.state = MappingState::Active;
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.add(active));
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.reject("map-unknown"));
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.activate("other", "map-x", {}, "{}"));  // wrong rig
  r.reject("map-x");
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.activate("sim", "map-x", {}, "{}"));  // rejected
  QVERIFY(!r.active("sim").has_value());
  // A model that failed validation goes in only as rejected, and stays out of activation.
  MappingEntry failed = entry(root, "map-failed", 5);
  failed.validation = MappingValidation::Failed;
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.add(failed));
  failed.state = MappingState::Rejected;
  failed.notes = "P+ tracks worse than P- under contact";
  r.add(failed);
  QCOMPARE(r.find("map-failed")->validation, MappingValidation::Failed);
  QCOMPARE(catalog.get_mapping("map-failed")->validation, MappingValidation::Failed);
  QVERIFY_THROWS_EXCEPTION(ConfigError, r.activate("sim", "map-failed", {}, "{}"));
  QVERIFY(!r.active("sim").has_value());
}

void TstMappingPanel::panelListsModelsAndSwitchesActive() {
  const fs::path root = test::fresh_root("panel");
  Catalog catalog(root / "catalog.sqlite");
  CatalogMappingRegistry r(catalog, root);
  MappingEntry old_one = entry(root, "map-20261201-100000-0001", 1000);
  old_one.metrics_json = metrics(0.061);
  r.add(old_one);
  r.activate("sim", old_one.uid, old_one.folder, old_one.metrics_json);
  MappingEntry new_one = entry(root, "map-20261212-100000-0002", 2000);
  new_one.metrics_json = metrics(0.043);
  r.add(new_one);
  r.activate("sim", new_one.uid, new_one.folder, new_one.metrics_json);

  MappingPanel panel(r, "sim", nullptr, nullptr);
  panel.resize(620, 760);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QTableWidget* history = panel.historyTable();
  QCOMPARE(history->rowCount(), 2);
  QCOMPARE(history->item(0, 0)->text(), QString::fromStdString(new_one.uid));  // newest first
  QCOMPARE(history->item(0, 1)->text(), QStringLiteral("active"));
  QCOMPARE(history->item(1, 1)->text(), QStringLiteral("retired"));
  QCOMPARE(history->item(0, 4)->text(), QStringLiteral("0.0430"));
  QVERIFY(panel.activeLabel()->text().contains(QString::fromStdString(new_one.uid)));
  // The active model's metrics: P− / P+ / polynomial rows.
  QCOMPARE(panel.metricsTable()->rowCount(), 3);
  QCOMPARE(panel.metricsTable()->item(1, 2)->text(), QStringLiteral("0.0430"));
  QVERIFY(!panel.makeActiveButton()->isEnabled());  // the active one is selected

  // Switch back to the earlier model.
  QSignalSpy changed(&panel, &MappingPanel::activeMappingChanged);
  history->selectRow(1);
  QVERIFY(panel.makeActiveButton()->isEnabled());
  QCOMPARE(panel.metricsTable()->item(1, 2)->text(), QStringLiteral("0.0610"));
  QTest::mouseClick(panel.makeActiveButton(), Qt::LeftButton);
  QCOMPARE(changed.count(), 1);
  QCOMPARE(r.active("sim")->uid, old_one.uid);
  QCOMPARE(r.find(new_one.uid)->state, MappingState::Retired);
  QCOMPARE(history->item(1, 1)->text(), QStringLiteral("active"));
  QVERIFY(panel.activeLabel()->text().contains(QString::fromStdString(old_one.uid)));
  QVERIFY(panel.messageLabel()->text().contains(QString::fromStdString(old_one.uid)));
}

// Report… reads the selected model's catalog metrics back as a calibration report and shows it
// with the wizard's view: here the committed quick-scale run (docs/results/quick-human-split,
// docs/RESULTS.md seed 1). Metrics that are no report give an error naming the model.
void TstMappingPanel::reportShowsAStoredModelsReport() {
  const fs::path root = test::fresh_root("panel_report");
  Catalog catalog(root / "catalog.sqlite");
  CatalogMappingRegistry r(catalog, root);
  std::ifstream in(std::string(SEEDUMI_SOURCE_DIR) + "/docs/results/quick-human-split/report.json");
  QVERIFY(in.good());
  nlohmann::json report = nlohmann::json::parse(in);
  report["scale"] = "quick";
  MappingEntry quick = entry(root, "map-20261220-023838-0003", 3000);
  quick.metrics_json = report.dump();
  r.add(quick);
  r.activate("sim", quick.uid, quick.folder, quick.metrics_json);
  MappingEntry broken = entry(root, "map-20261201-100000-0004", 1000);
  broken.metrics_json = metrics(0.05);  // the panel's figures only: no sample counts
  r.add(broken);

  MappingPanel panel(r, "sim", nullptr, nullptr);
  panel.resize(620, 760);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QCOMPARE(panel.historyTable()->item(0, 0)->text(), QString::fromStdString(quick.uid));
  panel.historyTable()->selectRow(0);
  QVERIFY(panel.reportButton()->isEnabled());
  QTest::mouseClick(panel.reportButton(), Qt::LeftButton);
  CalibrationReportView* view = panel.reportView();
  QVERIFY(view != nullptr);
  QVERIFY(QTest::qWaitForWindowExposed(view->window()));
  QVERIFY(view->window()->windowTitle().contains("scale quick"));
  QTableWidget* objects = view->objectTable();
  QCOMPARE(objects->rowCount(), 5);
  // Each object's P+/P− under contact, from the report's own per-object figures.
  for (int row = 0; row < objects->rowCount(); ++row) {
    const std::string object = objects->item(row, 0)->text().toStdString();
    const double minus = report["mappings"]["p_minus"]["per_object"][object]["contact_rmse_rad"];
    const double plus = report["mappings"]["p_plus"]["per_object"][object]["contact_rmse_rad"];
    QCOMPARE(objects->item(row, 3)->text(), QString::number(plus / minus, 'f', 2));
  }
  QVERIFY2(view->summaryLabel()->text().contains("Validation: passed"),
           qPrintable(view->summaryLabel()->text()));
  QVERIFY(view->heatmap()->maxValue() > 0.0);
  if (qEnvironmentVariableIsSet("SEEDUMI_SCREENSHOT_DIR")) {
    const QString dir = qEnvironmentVariable("SEEDUMI_SCREENSHOT_DIR");
    QVERIFY(view->window()->grab().save(dir + "/studio-mapping-report.png"));
  }

  panel.historyTable()->selectRow(1);
  QCOMPARE(panel.openReport(), nullptr);
  QVERIFY(panel.messageLabel()->text().contains(QString::fromStdString(broken.uid)));
  QVERIFY2(panel.messageLabel()->text().contains("free_samples"),
           qPrintable(panel.messageLabel()->text()));
}

QTEST_MAIN(TstMappingPanel)
#include "tst_mapping_panel.moc"
