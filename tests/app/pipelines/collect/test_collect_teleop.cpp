// The teleop method of the lockstep collection, in process and short (the first second of the
// ball task, through the sim's debug inverse so no calibration is needed; the CLI test drives a
// learned mapping): the robot side is recorded with every frame and no drop, the episode is a
// teleoperation episode of the same seed and start as the human method's, and the loop ran on
// the sim clock for every tick.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/pipelines/collect/collect_task.hpp"
#include "app/pipelines/teleop/teleop_mapper.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

struct Fixture {
  explicit Fixture(const std::string& name)
      : root(std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / name) {
    std::filesystem::remove_all(root);
    std::filesystem::create_directories(root);
  }
  std::filesystem::path root;
};

CollectOptions first_second_of_ball() {
  CollectOptions o;
  o.task = load_task_spec(default_task_file("ball"));
  o.task.duration_s = 1.0;
  o.episodes = 1;
  o.seed = 5;
  return o;
}

std::string start_of(const CollectedEpisode& e) {
  const EpisodeReader reader = EpisodeReader::open(e.folder / kEpisodeFile);
  return reader.header().header.extra.at("sim_task_start");
}

TEST(CollectTeleop, TheRobotSideIsRecordedInLockstepFromTheHumanMethodsStart) {
  Fixture f("collect_teleop");
  DataRoot data(f.root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  const std::unique_ptr<TeleopMapper> mapper = sim_ideal_debug_mapper(kDefaultRobotExoSeed);
  CollectOptions o = first_second_of_ball();
  o.method = CollectMethod::Teleop;
  o.teleop.mapper = mapper.get();
  o.teleop.latency = SimLatencyParams{2.0, 3.0};
  const CollectReport report = collect_task_demos(store, catalog, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);
  const CollectedEpisode& e = report.episodes[0];
  EXPECT_EQ(e.seed, episode_seed(5, 0));
  EXPECT_EQ(e.dropped, 0u);
  EXPECT_EQ(e.encoder_samples, 1000u);  // the robot's encoders
  EXPECT_EQ(e.frames, 31u);
  ASSERT_TRUE(e.teleop);
  EXPECT_EQ(e.teleop->state, TeleopState::Finished);
  EXPECT_EQ(e.teleop->human_samples, 1000u);
  EXPECT_EQ(e.teleop->stream_losses, 0u);
  EXPECT_EQ(e.teleop->sample_to_command.count, 1000u);
  EXPECT_EQ(e.teleop->sample_to_command.max_ms, 0.0);  // the loop takes no sim time
  EXPECT_EQ(e.step_wall.count, 1000u);
  EXPECT_EQ(e.verdict.detector, "ball_in_basket");

  const auto row = catalog.get_episode(e.uid);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->kind, EpisodeKind::Teleoperation);
  EXPECT_TRUE(row->mapping_uid.empty());  // the debug inverse is not a catalog mapping
  EXPECT_NE(row->notes.find("sim-ideal-debug"), std::string::npos) << row->notes;
  const EpisodeReader reader = EpisodeReader::open(e.folder / kEpisodeFile);
  for (const char* stream : {"robot_encoders", "robot_commands", "robot_joint_state"})
    EXPECT_EQ(reader.stream(stream).rows, 1000u) << stream;
  EXPECT_EQ(reader.stream("wrist_pose").rows, 200u);
  EXPECT_EQ(reader.header().header.extra.at("teleop_latency"),
            "hand transport 2.000000 ms, servo 3.000000 ms");
  // Every stream on the same sim clock: host - device is one constant.
  const auto enc = reader.read_encoders("robot_encoders", 0, 1000);
  const auto frames = reader.read_frames("fisheye", 0, reader.stream("fisheye").rows);
  EXPECT_EQ(enc.back().t.device_ns, kNsPerSecond);
  EXPECT_EQ(enc.back().t.host_ns - enc.back().t.device_ns,
            frames[0].t.host_ns - frames[0].t.device_ns);

  CollectOptions human = first_second_of_ball();
  human.video = CollectVideo::Off;
  const CollectReport h = collect_task_demos(store, catalog, human, CancelToken{});
  ASSERT_EQ(h.episodes.size(), 1u);
  EXPECT_EQ(h.episodes[0].seed, e.seed);
  EXPECT_EQ(start_of(h.episodes[0]), start_of(e));
}

TEST(CollectTeleop, ARunWithoutAMapperIsRefused) {
  Fixture f("collect_teleop_refused");
  DataRoot data(f.root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  CollectOptions o = first_second_of_ball();
  o.method = CollectMethod::Teleop;
  EXPECT_THROW(collect_task_demos(store, catalog, o, CancelToken{}), ConfigError);
  EXPECT_TRUE(catalog.list_episodes().empty());
}

}  // namespace
}  // namespace seedumi
