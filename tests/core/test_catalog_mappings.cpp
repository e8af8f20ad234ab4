// Mapping models in the catalog: one active per rig, failed validation never active.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "tests/core/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace seedumi;
using seedumi::test::TempDir;

namespace {

MappingRecord model(const std::string& uid, const std::string& rig,
                    MappingValidation validation = MappingValidation::Passed) {
  MappingRecord m;
  m.uid = uid;
  m.rig = rig;
  m.kind = "p_plus";
  m.relative_path = "mappings/" + uid;
  m.validation = validation;
  m.metrics_json = R"({"contact_rmse_rad": 0.012})";
  return m;
}

std::string add_episode(Catalog& c, const std::string& uid) {
  EpisodeRecord e;
  e.uid = uid;
  e.kind = EpisodeKind::RobotReplay;
  e.started_ns = 1'000;
  c.begin_episode(e);
  return uid;
}

}  // namespace

TEST(CatalogMappings, OneActivePerRigAndActivationRetiresThePrevious) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);  // 3 added mapping_models
  c.register_mapping(model("map-a", "sim"));
  MappingRecord b = model("map-b", "sim");
  b.parent_uid = "map-a";
  b.created_ns = c.get_mapping("map-a")->created_ns + 1;
  c.register_mapping(b);
  c.register_mapping(model("map-real", "lab_hand_1"));
  EXPECT_FALSE(c.active_mapping("sim").has_value());
  EXPECT_EQ(c.get_mapping("map-a")->status, MappingStatus::Candidate);

  c.activate_mapping("map-a");
  c.activate_mapping("map-real");
  ASSERT_TRUE(c.active_mapping("sim").has_value());
  EXPECT_EQ(c.active_mapping("sim")->uid, "map-a");
  EXPECT_TRUE(c.active_mapping("sim")->activated_ns.has_value());

  c.activate_mapping("map-b");
  EXPECT_EQ(c.active_mapping("sim")->uid, "map-b");
  EXPECT_EQ(c.get_mapping("map-a")->status, MappingStatus::Retired);
  EXPECT_EQ(c.active_mapping("lab_hand_1")->uid, "map-real");  // other rigs untouched
  EXPECT_EQ(c.get_mapping("map-b")->parent_uid, "map-a");

  // Switching back to an earlier model.
  c.activate_mapping("map-a");
  EXPECT_EQ(c.active_mapping("sim")->uid, "map-a");
  EXPECT_EQ(c.get_mapping("map-b")->status, MappingStatus::Retired);

  const auto sim = c.mappings("sim");
  ASSERT_EQ(sim.size(), 2u);
  EXPECT_EQ(sim.front().uid, "map-b");  // newest first
  EXPECT_EQ(c.mappings().size(), 3u);
  EXPECT_EQ(sim.back().metrics_json, R"({"contact_rmse_rad": 0.012})");
}

TEST(CatalogMappings, AModelThatFailedValidationIsNeverActivated) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.register_mapping(model("map-good", "sim"));
  c.activate_mapping("map-good");
  c.register_mapping(model("map-bad", "sim", MappingValidation::Failed));
  EXPECT_EQ(c.get_mapping("map-bad")->status, MappingStatus::Rejected);
  try {
    c.activate_mapping("map-bad");
    FAIL() << "a failed model was activated";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("failed validation"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.active_mapping("sim")->uid, "map-good");      // the good one still drives the rig
  EXPECT_THROW(c.reject_mapping("map-good"), ConfigError);  // active: activate another first
  c.retire_mapping("map-good");
  EXPECT_FALSE(c.active_mapping("sim").has_value());
}

TEST(CatalogMappings, BadRecordsAreRefusedByName) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.register_mapping(model("map-a", "sim"));
  EXPECT_THROW(c.register_mapping(model("map-a", "sim")), ConfigError);  // duplicate
  EXPECT_THROW(c.register_mapping(model("../x", "sim")), ConfigError);   // unsafe uid
  EXPECT_THROW(c.register_mapping(model("map-c", "")), ConfigError);     // no rig
  MappingRecord outside = model("map-d", "sim");
  outside.relative_path = "../elsewhere";
  EXPECT_THROW(c.register_mapping(outside), ConfigError);
  MappingRecord orphan = model("map-e", "sim");
  orphan.parent_uid = "map-nope";
  try {
    c.register_mapping(orphan);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("map-nope"), std::string::npos) << e.what();
  }
  EXPECT_THROW(c.activate_mapping("map-nope"), ConfigError);
  EXPECT_EQ(c.mappings().size(), 1u);
}

TEST(CatalogMappings, TheMappingThatDroveAnEpisodeIsRecorded) {
  TempDir dir;
  Catalog c(dir.path() / "catalog.sqlite");
  c.register_mapping(model("map-a", "sim"));
  const std::string ep = add_episode(c, "ep-replay-1");
  c.set_episode_mapping(ep, "map-a");
  EXPECT_EQ(c.get_episode(ep)->mapping_uid, "map-a");
  EXPECT_THROW(c.set_episode_mapping(ep, "map-nope"), ConfigError);
  EXPECT_THROW(c.set_episode_mapping("ep-nope", "map-a"), ConfigError);
}
