// The lockstep collection: a short episode of each task is filed with its
// task, seed, start poses, detector and verdict, and its fisheye has a frame
// for every 30 fps camera tick of the sim clock, with no gap.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/pipelines/collect/collect_task.hpp"
#include "core/episode/episode_reader.hpp"

namespace seedumi {
namespace {

TEST(CollectTask, LockstepEpisodeCarriesTheTaskAndEveryFrame) {
  const std::filesystem::path root =
      std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "collect_task";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  DataRoot data(root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  CollectOptions o;
  o.task = load_task_spec(default_task_file("ball"));
  o.task.duration_s = 1.0;  // the first second: approach only, a few seconds of test
  o.episodes = 1;
  o.seed = 5;
  const CollectReport report = collect_task_demos(store, catalog, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);
  const CollectedEpisode& e = report.episodes[0];
  EXPECT_EQ(e.seed, episode_seed(5, 0));
  EXPECT_EQ(e.dropped, 0u);
  EXPECT_EQ(e.encoder_samples, 1000u);

  const auto row = catalog.get_episode(e.uid);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->task, "ball_throwing");
  ASSERT_TRUE(row->success.has_value());
  EXPECT_FALSE(*row->success);  // one second in, the ball is still on the table
  EXPECT_NE(row->notes.find("ball_in_basket"), std::string::npos) << row->notes;

  const EpisodeReader reader = EpisodeReader::open(e.folder / kEpisodeFile);
  const auto& extra = reader.header().header.extra;
  EXPECT_EQ(extra.at("sim_task"), "ball");
  EXPECT_EQ(extra.at("sim_task_seed"), std::to_string(e.seed));
  EXPECT_EQ(extra.at("sim_task_detector"), "ball_in_basket");
  const auto start = nlohmann::json::parse(extra.at("sim_task_start"));
  ASSERT_EQ(start.size(), 2u);
  EXPECT_EQ(start[0]["body"], "ball");

  const auto events = reader.read_events("events", 0, reader.stream("events").rows);
  bool labelled = false;
  for (const auto& ev : events)
    labelled = labelled || (ev.kind == EventKind::Label &&
                            ev.text.find("detector ball_in_basket: failure") != std::string::npos);
  EXPECT_TRUE(labelled);

  // Lockstep: frames == duration x 30 (+ the frame at t = 0), one per 33.3 ms of sim time.
  const auto frames = reader.read_frames("fisheye", 0, reader.stream("fisheye").rows);
  ASSERT_EQ(frames.size(), 31u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].frame_index, static_cast<std::int64_t>(i));
    const TimeNs due = static_cast<TimeNs>(i) * 33'333'333;
    EXPECT_LE(frames[i].t.device_ns, due + kNsPerMs);
    EXPECT_GT(frames[i].t.device_ns + kNsPerMs, due);
  }
  // Every stream on the same sim clock: host - device is one constant.
  const auto enc = reader.read_encoders("human_encoders", 0, 1000);
  EXPECT_EQ(enc.back().t.device_ns, kNsPerSecond);
  EXPECT_EQ(enc.back().t.host_ns - enc.back().t.device_ns,
            frames[0].t.host_ns - frames[0].t.device_ns);
}

}  // namespace
}  // namespace seedumi
