// A collection session through the controller: staging, commit, catalog.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/recorder/recording_controller.hpp"
#include "core/recorder/recovery.hpp"
#include "core/storage/manifest.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

struct Fixture : ::testing::Test {
  fs::path dir =
      fs::temp_directory_path() / ("seedumi-ctl-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  RecorderOptions options() const {
    RecorderOptions o;
    o.video = VideoMode::Off;
    return o;
  }
};

void feed(StreamHub& hub, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) {
    EncoderSample s;
    s.t = {TimeNs(i), monotonic_now_ns()};
    s.seq = i;
    hub.on_encoders(EncoderSide::Human, s);
    hub.on_encoders(EncoderSide::Robot, s);
  }
}

}  // namespace

TEST_F(Fixture, EpisodesMoveIntoPlaceAndTheCatalogFollows) {
  EpisodeStore store{DataRoot(dir)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  RecordingController ctl(store, catalog, hub, options(), "test", "synthetic");

  EpisodeRequest req;
  req.task = "screw_driving";
  req.object = "rigid_block";
  req.operator_name = "ana";
  const auto uid = ctl.start_episode(req);
  EXPECT_TRUE(ctl.recording());
  EXPECT_TRUE(fs::exists(store.root().staging_dir() / uid));
  EXPECT_EQ(catalog.get_episode(uid)->status, EpisodeStatus::Recording);
  EXPECT_THROW(ctl.start_episode(req), ConfigError);  // one at a time
  feed(hub, 500);
  const auto summary = ctl.stop_episode();
  EXPECT_TRUE(summary.error.empty()) << summary.error;
  EXPECT_EQ(summary.status, EpisodeStatus::Complete);
  EXPECT_FALSE(fs::exists(store.root().staging_dir() / uid));
  EXPECT_EQ(summary.folder, store.final_dir(ctl.session_uid(), uid));
  EXPECT_NO_THROW(verify_manifest(summary.folder, read_manifest(summary.folder)));
  EXPECT_FALSE(fs::exists(summary.folder / ".lock"));

  const auto row = catalog.get_episode(uid);
  ASSERT_TRUE(row.has_value());
  EXPECT_EQ(row->status, EpisodeStatus::Complete);
  EXPECT_EQ(store.root().path() / row->relative_path, summary.folder);
  EXPECT_EQ(row->task, "screw_driving");

  const auto reader = EpisodeReader::open(summary.folder / kEpisodeFile);
  EXPECT_EQ(reader.stream("human_encoders").rows, 500u);
  const auto events = reader.read_events("events", 0, reader.stream("events").rows);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, EventKind::Start);
  EXPECT_EQ(events[1].kind, EventKind::Stop);
  EXPECT_EQ(reader.header().header.operator_name, "ana");

  // Samples after stop go nowhere; a second episode gets its own folder.
  feed(hub, 10);
  const auto uid2 = ctl.start_episode(req);
  feed(hub, 20);
  const auto s2 = ctl.stop_episode();
  EXPECT_NE(uid, uid2);
  EXPECT_EQ(EpisodeReader::open(s2.folder / kEpisodeFile).stream("human_encoders").rows, 20u);
}

TEST_F(Fixture, BadRequestLeavesNoFolderAndNoRow) {
  EpisodeStore store{DataRoot(dir)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  RecordingController ctl(store, catalog, hub, options(), "test", "synthetic");
  EpisodeRequest req;
  req.task = "juggling";
  try {
    ctl.start_episode(req);
    FAIL() << "an unknown task must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("juggling"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(ctl.recording());
  EXPECT_TRUE(fs::is_empty(store.root().staging_dir()));
  EXPECT_TRUE(catalog.list_episodes().empty());
}

TEST_F(Fixture, MissingCodecIsAClearErrorAndNothingIsLeftBehind) {
  EpisodeStore store{DataRoot(dir)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  RecorderOptions o;
  o.video_config.codec = "no_such_codec";
  RecordingController ctl(store, catalog, hub, o, "test", "synthetic");
  try {
    ctl.start_episode({});
    FAIL() << "a missing codec must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_codec"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(store.root().staging_dir()));
  EXPECT_TRUE(catalog.list_episodes().empty());
}

TEST_F(Fixture, UnwritableDataFolderIsAClearError) {
  if (::geteuid() == 0) {
    // root writes anywhere; use a path under a regular file instead.
    const auto file = dir / "not-a-folder";
    std::ofstream(file) << "x";
    EXPECT_THROW(EpisodeStore{DataRoot(file / "data")}, IoError);
    return;
  }
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(EpisodeStore{DataRoot(dir / "data")}, IoError);
  fs::permissions(dir, fs::perms::owner_all);
}

TEST_F(Fixture, RecoveryLeavesLiveEpisodesAlone) {
  EpisodeStore store{DataRoot(dir)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  RecordingController ctl(store, catalog, hub, options(), "test", "synthetic");
  const auto uid = ctl.start_episode({});
  feed(hub, 100);
  // A second process (here: a second store) looking for crashed episodes
  // must not touch the one this controller is writing.
  EpisodeStore other{DataRoot(dir)};
  Catalog other_catalog(store.root().catalog_path());
  EXPECT_TRUE(recover_abandoned(other, other_catalog).empty());
  EXPECT_EQ(catalog.get_episode(uid)->status, EpisodeStatus::Recording);
  EXPECT_EQ(ctl.stop_episode().status, EpisodeStatus::Complete);
}

// The studio rebuilds its rig mid-session (a sim task runs its own rig file): the next episode's
// header names the new rig; the one in progress keeps its own, and the change waits for it.
TEST_F(Fixture, SetRigNamesTheRigOfTheNextEpisodes) {
  EpisodeStore store{DataRoot(dir)};
  Catalog catalog(store.root().catalog_path());
  StreamHub hub;
  RecordingController ctl(store, catalog, hub, options(), "test", "sim");
  ctl.start_episode({});
  feed(hub, 10);
  EXPECT_THROW(ctl.set_rig("sim-task-spray"), ConfigError);
  const auto first = ctl.stop_episode();
  EXPECT_EQ(EpisodeReader::open(first.folder / kEpisodeFile).header().header.rig, "sim");
  ctl.set_rig("sim-task-spray");
  EXPECT_EQ(ctl.rig(), "sim-task-spray");
  ctl.start_episode({});
  feed(hub, 10);
  const auto second = ctl.stop_episode();
  EXPECT_EQ(EpisodeReader::open(second.folder / kEpisodeFile).header().header.rig,
            "sim-task-spray");
}
