// The observation a policy gets at rollout is the sample it was trained on:
// a sim episode is recorded, its streams are replayed in arrival order into
// the live builder (LiveObservation), and at every tick k the live
// observation equals the exporter's sample k (EpisodeSampler, what
// `seedumi export` writes): the same image bytes, the same state vector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app/pipelines/collect/collect_task.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/export/episode_samples.hpp"
#include "core/policy/live_observation.hpp"
#include "core/video/video_reader.hpp"

namespace seedumi {
namespace {

// Equal, NaN included (an encoder error is NaN on both sides).
bool same(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::memcmp(&x, &y, sizeof x) == 0 || x == y;
         });
}

struct Recorded {
  std::vector<TimeNs> enc_t, pose_t, frame_t;
  std::vector<EncoderSample> enc;
  std::vector<Pose> poses;
  std::vector<std::int64_t> pts_us;
};

Recorded read_streams(const std::filesystem::path& folder) {
  const EpisodeReader r = EpisodeReader::open(folder / kEpisodeFile);
  const TimeNs origin = r.header().header.start_anchor.monotonic_ns;
  Recorded out;
  out.enc = r.read_encoders("human_encoders", 0, r.stream("human_encoders").rows);
  for (const auto& e : out.enc) out.enc_t.push_back(e.t.host_ns - origin);
  const std::size_t poses = r.stream("wrist_pose").rows;
  out.pose_t = r.read_int64("wrist_pose", "t_host_ns", 0, poses);
  const auto p = r.read_float64("wrist_pose", "position_m", 0, poses);
  const auto q = r.read_float64("wrist_pose", "orientation_wxyz", 0, poses);
  for (std::size_t i = 0; i < poses; ++i) {
    out.pose_t[i] -= origin;
    out.poses.push_back({{p[3 * i], p[3 * i + 1], p[3 * i + 2]},
                         {q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]}});
  }
  const std::size_t frames = r.stream("fisheye").rows;
  out.frame_t = r.read_int64("fisheye", "t_host_ns", 0, frames);
  for (TimeNs& t : out.frame_t) t -= origin;
  out.pts_us = r.read_int64("fisheye", "video_pts_us", 0, frames);
  return out;
}

void expect_live_equals_export(const std::filesystem::path& folder, const SampleOptions& options) {
  const Recorded rec = read_streams(folder);  // closes the file before the sampler opens it
  SamplerConfig config;
  config.sample = options;
  config.state_source = EncoderSide::Human;
  config.command_source = CommandSource::External;  // a human demo: the command is not compared
  config.external_commands.t_ns = {0, 60 * kNsPerSecond};
  config.external_commands.position_rad = {JointVector{}, JointVector{}};
  EpisodeSampler sampler = EpisodeSampler::open(folder, config);
  ASSERT_GT(sampler.sample_count(), 20u);

  LiveObservation live(options, sampler.sampled_span().begin_ns);
  VideoReader video(folder / kVideoFile);
  std::size_t ie = 0, ip = 0, iframe = 0;
  // The next sample to arrive, whichever stream it is on: the live order.
  const auto push_next = [&]() -> bool {
    const TimeNs inf = std::numeric_limits<TimeNs>::max();
    const TimeNs te = ie < rec.enc_t.size() ? rec.enc_t[ie] : inf;
    const TimeNs tp = ip < rec.pose_t.size() ? rec.pose_t[ip] : inf;
    const TimeNs tf = iframe < rec.frame_t.size() ? rec.frame_t[iframe] : inf;
    if (te == inf && tp == inf && tf == inf) return false;
    if (te <= tp && te <= tf) {
      live.push_encoders(te, rec.enc[ie].angle_rad, rec.enc[ie].error_flags);
      ++ie;
    } else if (tp <= tf) {
      live.push_pose(tp, rec.poses[ip++]);
    } else {
      const DecodedFrame& f = video.frame_at(rec.pts_us[iframe]);
      live.push_frame(tf, {f.bgr.data(), f.width, f.height, 0, PixelOrder::Bgr});
      ++iframe;
    }
    return true;
  };

  EpisodeSample exported;
  ObservationSample observed;
  std::size_t compared = 0;
  for (std::int64_t k = 0; sampler.next(exported); ++k) {
    while (!live.ready(k)) ASSERT_TRUE(push_next()) << "tick " << k << " never became ready";
    live.build(k, observed);
    ASSERT_EQ(exported.frame_index, k);
    ASSERT_EQ(observed.image_rgb.size(), exported.observation.image_rgb.size());
    ASSERT_TRUE(observed.image_rgb == exported.observation.image_rgb) << "image of tick " << k;
    ASSERT_TRUE(same(observed.state(), exported.observation.state())) << "state of tick " << k;
    ++compared;
  }
  EXPECT_EQ(compared, sampler.sample_count());
}

TEST(LiveObservation, EqualsTheExportedSampleAtEveryTick) {
  const std::filesystem::path root =
      std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "live_observation";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  DataRoot data(root);
  EpisodeStore store(data);
  Catalog catalog(data.catalog_path());
  CollectOptions o;
  o.task = load_task_spec(default_task_file("ball"));
  o.task.duration_s = 1.0;
  o.seed = 3;
  const CollectReport report = collect_task_demos(store, catalog, o, CancelToken{});
  ASSERT_EQ(report.episodes.size(), 1u);
  const std::filesystem::path folder = report.episodes[0].folder;

  SampleOptions fisheye;  // 224 x 224, the paper's observation (image, e_t)
  expect_live_equals_export(folder, fisheye);

  SampleOptions with_wrist;  // another size, the wrist pose in the state, rot6d, relative
  with_wrist.image_width = 160;
  with_wrist.image_height = 120;
  with_wrist.wrist_in_observation = WristInObservation::Included;
  with_wrist.wrist_rotation = WristRotation::Rot6d;
  expect_live_equals_export(folder, with_wrist);
}

TEST(LiveObservation, RefusesATickNotYetReachedOrGoingBack) {
  LiveObservation live(SampleOptions{}, 0);
  EXPECT_FALSE(live.ready(0));
  ObservationSample out;
  EXPECT_THROW(live.build(0, out), ConfigError);
  const std::vector<std::uint8_t> px(8 * 8 * 3, 100);
  live.push_frame(0, {px.data(), 8, 8, 0, PixelOrder::Bgr});
  live.push_encoders(0, JointVector{}, 0);
  live.push_pose(0, Pose{});
  EXPECT_TRUE(live.ready(0));
  EXPECT_FALSE(live.ready(1));  // t_1 = 33.3 ms: no encoder sample after it yet
  live.build(0, out);
  EXPECT_EQ(out.image_rgb.size(), 224u * 224u * 3u);
  EXPECT_THROW(live.build(0, out), ConfigError);
}

}  // namespace
}  // namespace seedumi
