// Loading an episode for review: streams in memory, pose and frame at a time,
// seeks that decode the right frame, trims validated, clear errors by file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/review/discrepancy.hpp"
#include "core/review/review_catalog.hpp"
#include "core/review/review_episode.hpp"
#include "core/storage/episode_store.hpp"
#include "tests/core/review_test_episode.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

constexpr TimeNs kMs = 1'000'000;

// One recording shared by the tests of this file (recording costs seconds).
class ReviewEpisodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("seedumi-review");
    root_ = new test::ReviewDataRoot(dir_->path());
    uid_ = new std::string(root_->record(2.5, EpisodeKind::HumanDemo, {500 * kMs, 1500 * kMs}));
  }
  static void TearDownTestSuite() {
    delete uid_;
    delete root_;
    delete dir_;
  }
  static fs::path folder() { return root_->folder(*uid_); }

  static test::TempDir* dir_;
  static test::ReviewDataRoot* root_;
  static std::string* uid_;
};
test::TempDir* ReviewEpisodeTest::dir_ = nullptr;
test::ReviewDataRoot* ReviewEpisodeTest::root_ = nullptr;
std::string* ReviewEpisodeTest::uid_ = nullptr;

TEST_F(ReviewEpisodeTest, LoadsEveryJointStreamAndTheFrameTable) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  EXPECT_EQ(ep.uid(), *uid_);
  for (ReviewTrack t :
       {ReviewTrack::HumanEncoders, ReviewTrack::RobotEncoders, ReviewTrack::RobotJointState}) {
    ASSERT_NE(ep.track(t), nullptr);
    EXPECT_EQ(ep.track(t)->rows(), 2500u);
    EXPECT_EQ(ep.track(t)->width, kJointCount);
  }
  // 30 fps over 2.5 s.
  EXPECT_EQ(ep.frames().size(), 75u);
  EXPECT_TRUE(ep.has_video()) << ep.video_problem();
  const TimeNs first = ep.track(ReviewTrack::HumanEncoders)->t_ns.front();
  EXPECT_GE(first, 0);
  EXPECT_GE(ep.duration_ns(), first + 2499 * kMs);
  ASSERT_EQ(ep.recorded_marks().size(), 2u);
  EXPECT_EQ(ep.recorded_marks()[0].t_ns, first + 500 * kMs);
  EXPECT_EQ(ep.recorded_marks()[1].text, "mark 2");
  EXPECT_GT(ep.open_timings().total_ms, 0.0);
}

TEST_F(ReviewEpisodeTest, TracksHoldExactlyTheFileValuesNarrowedToFloat) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  const EpisodeReader reader = EpisodeReader::open(folder() / kEpisodeFile);
  const TimeNs origin = reader.header().header.start_anchor.monotonic_ns;
  const struct {
    ReviewTrack track;
    const char* stream;
    const char* column;
  } cases[] = {{ReviewTrack::HumanEncoders, "human_encoders", "angle_rad"},
               {ReviewTrack::RobotEncoders, "robot_encoders", "angle_rad"},
               {ReviewTrack::RobotJointState, "robot_joint_state", "position_rad"}};
  for (const auto& c : cases) {
    const std::size_t rows = reader.stream(c.stream).rows;
    const std::vector<double> want = reader.read_float64(c.stream, c.column, 0, rows);
    const std::vector<std::int64_t> t = reader.read_int64(c.stream, "t_host_ns", 0, rows);
    const JointTrack* track = ep.track(c.track);  // the joint state: read here, on first use
    ASSERT_NE(track, nullptr) << c.stream << ": " << ep.track_problem(c.track);
    EXPECT_TRUE(ep.track_problem(c.track).empty());
    ASSERT_EQ(track->values_rad.size(), want.size()) << c.stream;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < want.size(); ++i)
      differ += track->values_rad[i] != static_cast<float>(want[i]);
    EXPECT_EQ(differ, 0u) << c.stream;
    ASSERT_EQ(track->t_ns.size(), rows);
    EXPECT_EQ(track->t_ns.front(), t.front() - origin);
    EXPECT_EQ(track->t_ns.back(), t.back() - origin);
    // A part of the column read on its own is the same part of the whole.
    const std::vector<float> part = reader.read_float64_as_float(c.stream, c.column, 1000, 1003);
    ASSERT_EQ(part.size(), 3 * kJointCount);
    for (std::size_t i = 0; i < part.size(); ++i)
      EXPECT_EQ(part[i], track->values_rad[1000 * kJointCount + i]) << c.stream << " " << i;
  }
  EXPECT_THROW(reader.read_float64_as_float("human_encoders", "seq", 0, 1), FormatError);
  EXPECT_THROW(reader.read_float64_as_float("human_encoders", "angle_rad", 0, 2501), ConfigError);
  EXPECT_THROW(reader.read_float64_as_float("no_stream", "angle_rad", 0, 1), FormatError);
}

TEST_F(ReviewEpisodeTest, JointsAtTimeAreTheLastSampleAtOrBefore) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  const TimeNs first = ep.track(ReviewTrack::HumanEncoders)->t_ns.front();
  EXPECT_FALSE(ep.joints_at(ReviewTrack::HumanEncoders, first - 1).has_value());
  // 1234.5 ms into the feed: sample 1234 is the last at or before it.
  const auto q = ep.joints_at(ReviewTrack::HumanEncoders, first + 1234 * kMs + kMs / 2);
  ASSERT_TRUE(q.has_value());
  const JointVector want = paced_human_angles(1.234, 4.0);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_NEAR((*q)[j], want[j], 1e-6) << j;
  const auto r = ep.joints_at(ReviewTrack::RobotEncoders, first + 1234 * kMs);
  const JointVector want_r = paced_robot_angles(1.234, 4.0);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_NEAR((*r)[j], want_r[j], 1e-6) << j;
}

TEST_F(ReviewEpisodeTest, SeekDecodesTheFrameOnScreenAtThatTime) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  const auto& frames = ep.frames();
  ASSERT_GE(frames.size(), 40u);
  // Just before frame 40's time frame 39 is on screen; at its time, frame 40.
  EXPECT_EQ(ep.frame_at(frames[40].t_ns - 1), 39u);
  EXPECT_EQ(ep.frame_at(frames[40].t_ns), 40u);
  EXPECT_EQ(ep.frame_at(-5 * kMs), 0u);
  EXPECT_EQ(ep.frame_at(ep.duration_ns() + 1000 * kMs), frames.size() - 1);
  // Backwards and forwards, across keyframes (one every 15 frames).
  for (std::size_t i : {60u, 3u, 44u, 45u, 17u, 74u, 0u}) {
    const DecodedFrame f = ep.decode_frame(i);
    EXPECT_EQ(f.index, frames[i].frame_index) << i;
    EXPECT_EQ(f.pts_us, frames[i].video_pts_us) << i;
    EXPECT_NEAR(test::mean_level(f.bgr), test::frame_level(frames[i].frame_index), 3.0) << i;
  }
  EXPECT_THROW(ep.decode_frame(frames.size()), ConfigError);
}

TEST_F(ReviewEpisodeTest, TrimIsValidatedAgainstTheEpisode) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  EXPECT_EQ(ep.trimmed_span(), (TimeSpan{0, ep.duration_ns()}));
  ep.set_trim({200 * kMs, 900 * kMs});
  EXPECT_EQ(ep.trimmed_span(), (TimeSpan{200 * kMs, 900 * kMs}));
  ep.set_trim({std::nullopt, 900 * kMs});
  EXPECT_EQ(ep.trimmed_span(), (TimeSpan{0, 900 * kMs}));
  EXPECT_THROW(ep.set_trim({900 * kMs, 200 * kMs}), ConfigError);
  EXPECT_THROW(ep.set_trim({-1, std::nullopt}), ConfigError);
  EXPECT_THROW(ep.set_trim({std::nullopt, ep.duration_ns() + 1}), ConfigError);
  EXPECT_EQ(ep.trim(), (TrimSpan{std::nullopt, 900 * kMs}));  // a refused trim changes nothing
  try {
    ep.set_trim({900 * kMs, 900 * kMs});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(*uid_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("before the out point"), std::string::npos) << e.what();
  }
}

TEST(ReviewTrim, InAndOutAtThePlayhead) {
  const TimeNs d = 10'000 * kMs;
  TrimSpan t = trim_with_in({}, 2'000 * kMs, d, "ep");
  t = trim_with_out(t, 5'000 * kMs, d, "ep");
  EXPECT_EQ(t, (TrimSpan{2'000 * kMs, 5'000 * kMs}));
  EXPECT_THROW(trim_with_in(t, 5'000 * kMs, d, "ep"), ConfigError);
  EXPECT_THROW(trim_with_out(t, 1'000 * kMs, d, "ep"), ConfigError);
  EXPECT_THROW(trim_with_in({}, d, d, "ep"), ConfigError);
  EXPECT_THROW(trim_with_out({}, 0, d, "ep"), ConfigError);
  EXPECT_EQ(effective_span({}, d), (TimeSpan{0, d}));
}

TEST_F(ReviewEpisodeTest, CatalogReviewReadsAndWritesTheCatalogsTrim) {
  CatalogReview review(root_->catalog(), root_->path());
  EXPECT_EQ(review.episode_folder(*uid_), folder());
  EXPECT_EQ(review.kind(*uid_), EpisodeKind::HumanDemo);
  review.set_trim(*uid_, {100 * kMs, 700 * kMs});
  const auto rec = root_->catalog().get_episode(*uid_);
  EXPECT_EQ(rec->trim_in_ns, 100 * kMs);
  EXPECT_EQ(rec->trim_out_ns, 700 * kMs);
  EXPECT_EQ(review.trim(*uid_), (TrimSpan{100 * kMs, 700 * kMs}));
  review.set_trim(*uid_, {});
  EXPECT_FALSE(root_->catalog().get_episode(*uid_)->trim_in_ns.has_value());
  EXPECT_THROW(review.episode_folder("ep-nope"), ConfigError);
  bool listed = false;
  for (const auto& l : review.reviewable_episodes()) listed = listed || l.uid == *uid_;
  EXPECT_TRUE(listed);
}

TEST_F(ReviewEpisodeTest, DiscrepancyIsZeroWhileOpenAndGrowsUnderContact) {
  ReviewEpisode ep = ReviewEpisode::open(folder());
  const JointTrack& h = *ep.track(ReviewTrack::HumanEncoders);
  const JointTrack& r = *ep.track(ReviewTrack::RobotEncoders);
  const DiscrepancySeries s = discrepancy_series(h, r, ep.duration_ns(), 100 * kMs);
  ASSERT_EQ(s.bins.size(),
            static_cast<std::size_t>((ep.duration_ns() + 100 * kMs - 1) / (100 * kMs)));
  const TimeNs first = h.t_ns.front();
  // Feed time 0.2 s: hand open, no contact; 2.0 s: closed (period 4 s), contact.
  const auto& open_bin = s.bins[static_cast<std::size_t>((first + 200 * kMs) / (100 * kMs))];
  const auto& closed_bin = s.bins[static_cast<std::size_t>((first + 2000 * kMs) / (100 * kMs))];
  EXPECT_GT(open_bin.pairs, 0u);
  EXPECT_LT(open_bin.rms_rad, 1e-6f);
  EXPECT_GT(closed_bin.rms_rad, 0.01f);
  EXPECT_GE(closed_bin.max_abs_rad, closed_bin.rms_rad);
  const auto d = discrepancy_at(h, r, first + 2000 * kMs);
  ASSERT_TRUE(d.has_value());
  const JointVector hh = paced_human_angles(2.0, 4.0), rr = paced_robot_angles(2.0, 4.0);
  EXPECT_NEAR((*d)[5], std::fabs(hh[5] - rr[5]), 1e-6);
  EXPECT_THROW(discrepancy_series(h, r, ep.duration_ns(), 0), ConfigError);
}

TEST_F(ReviewEpisodeTest, ErrorsNameTheFile) {
  EXPECT_THROW(ReviewEpisode::open(dir_->path() / "no-such-episode"), IoError);
  // A copy with a truncated episode file: the manifest check names it.
  const fs::path copy = dir_->path() / "truncated-copy";
  fs::copy(folder(), copy, fs::copy_options::recursive);
  fs::resize_file(copy / kEpisodeFile, fs::file_size(copy / kEpisodeFile) / 2);
  try {
    ReviewEpisode::open(copy);
    FAIL() << "a truncated episode opened";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find((copy / kEpisodeFile).string()), std::string::npos)
        << e.what();
  }
  // A garbage video keeps the traces and says what is wrong with the video.
  const fs::path bad_video = dir_->path() / "bad-video-copy";
  fs::copy(folder(), bad_video, fs::copy_options::recursive);
  const auto size = fs::file_size(bad_video / kVideoFile);
  {
    std::ofstream out(bad_video / kVideoFile, std::ios::binary | std::ios::trunc);
    out << std::string(size, 'x');
  }
  ReviewEpisode ep = ReviewEpisode::open(bad_video);  // sizes still match the manifest
  EXPECT_FALSE(ep.has_video());
  EXPECT_NE(ep.video_problem().find((bad_video / kVideoFile).string()), std::string::npos)
      << ep.video_problem();
  EXPECT_NE(ep.track(ReviewTrack::HumanEncoders), nullptr);
  EXPECT_THROW(ep.decode_frame(0), ConfigError);
  EXPECT_THROW(ReviewEpisode::open(bad_video, ManifestCheck::Full), FormatError);
}

}  // namespace
