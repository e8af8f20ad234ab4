// The studio's mapping registry over the catalog: what the wizard activates is
// what `seedumi mapping list` and the paired-replay launcher see.
#include <QtTest>

#include "app/studio/catalog_mapping_registry.hpp"
#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

class TstCatalogMappingRegistry : public QObject {
  Q_OBJECT
 private slots:
  void activateRegistersSwitchesBackAndRejects();
  void refusesFoldersOutsideTheDataRootAndForeignRigs();
};

void TstCatalogMappingRegistry::activateRegistersSwitchesBackAndRejects() {
  test::TempDir dir;
  Catalog catalog(dir.path() / "catalog.sqlite");
  CatalogMappingRegistry registry(catalog, dir.path());
  registry.activate("sim", "map-a", dir.path() / "mappings" / "map-a", R"({"p_plus":{}})");
  QVERIFY(catalog.active_mapping("sim").has_value());
  QCOMPARE(catalog.active_mapping("sim")->uid, std::string("map-a"));
  QCOMPARE(catalog.active_mapping("sim")->relative_path, std::string("mappings/map-a"));
  QCOMPARE(registry.active("sim")->folder, dir.path() / "mappings" / "map-a");

  MappingEntry b;
  b.uid = "map-b";
  b.rig = "sim";
  b.folder = dir.path() / "mappings" / "map-b";
  b.created_ns = catalog.get_mapping("map-a")->created_ns + 1;
  registry.add(b);
  QVERIFY(registry.find("map-b")->state == MappingState::Candidate);
  registry.activate("sim", "map-b", b.folder, "{}");
  QVERIFY(registry.find("map-a")->state == MappingState::Retired);
  registry.activate("sim", "map-a", {}, "{}");  // back to the earlier one
  QCOMPARE(registry.active("sim")->uid, std::string("map-a"));
  QCOMPARE(registry.models("sim").size(), std::size_t{2});
  QCOMPARE(registry.models("sim").front().uid, std::string("map-b"));  // newest first

  MappingEntry c = b;
  c.uid = "map-c";
  registry.add(c);
  registry.reject("map-c");
  QVERIFY(catalog.get_mapping("map-c")->status == MappingStatus::Rejected);
  QVERIFY_THROWS_EXCEPTION(ConfigError, registry.activate("sim", "map-c", c.folder, "{}"));
  QVERIFY_THROWS_EXCEPTION(ConfigError, registry.reject("map-a"));  // active, not a candidate
}

void TstCatalogMappingRegistry::refusesFoldersOutsideTheDataRootAndForeignRigs() {
  test::TempDir dir;
  Catalog catalog(dir.path() / "catalog.sqlite");
  CatalogMappingRegistry registry(catalog, dir.path() / "data");
  QVERIFY_THROWS_EXCEPTION(ConfigError,
                           registry.activate("sim", "map-x", dir.path() / "elsewhere", "{}"));
  registry.activate("sim", "map-y", dir.path() / "data" / "mappings" / "map-y", "{}");
  QVERIFY_THROWS_EXCEPTION(ConfigError, registry.activate("lab_hand", "map-y", {}, "{}"));
  MappingEntry active;
  active.uid = "map-z";
  active.rig = "sim";
  active.folder = dir.path() / "data" / "mappings" / "map-z";
  active.state = MappingState::Active;
  QVERIFY_THROWS_EXCEPTION(ConfigError, registry.add(active));
  QVERIFY(!catalog.get_mapping("map-x").has_value());
}

QTEST_MAIN(TstCatalogMappingRegistry)
#include "tst_catalog_mapping_registry.moc"
