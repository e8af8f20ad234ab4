// Paired replay over the catalog: human_demo episodes replayed on the sim robot through a mapping,
// recorded as linked robot_replay episodes; D_map built from the pair on one clock.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "app/pipelines/calibration/paired_dataset.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "paired_replay_test_data.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
using seedumi::test::HumanEpisodeSpec;

namespace {

class PairedReplay : public ::testing::Test {
 protected:
  PairedReplay() : root_(dir_.path() / "data"), catalog_(make_catalog()) {}
  Catalog make_catalog() {
    root_.ensure_writable();
    return Catalog(root_.catalog_path());
  }
  std::string human(const HumanEpisodeSpec& spec = {}) {
    return test::record_human_episode(root_, catalog_, spec, next_random_++);
  }
  ReplayMapping polynomial() {
    const auto file = dir_.path() / "poly-identity.json";
    if (!std::filesystem::exists(file)) test::write_identity_polynomial(file);
    return ReplayMapping::load({ReplayMappingKind::Polynomial, file}, kDefaultReplayHistoryK);
  }
  std::filesystem::path folder_of(const std::string& uid) {
    return root_.path() / catalog_.get_episode(uid)->relative_path;
  }
  std::size_t recording_rows() const {
    return catalog_.episodes_in_status(EpisodeStatus::Recording).size();
  }

  test::TempDir dir_{"paired-replay"};
  DataRoot root_;
  Catalog catalog_;
  std::uint32_t next_random_ = 1;
};

TEST_F(PairedReplay, RecordsALinkedRobotReplayWithTheSourcesTiming) {
  const std::string h = human();
  ReplayMapping mapping = polynomial();
  std::vector<PairedReplayProgress> updates;
  PairedReplayOptions o;
  o.progress = [&](const PairedReplayProgress& p) { updates.push_back(p); };
  const auto t0 = std::chrono::steady_clock::now();
  const PairedReplayBatch batch = replay_human_episodes(root_, catalog_, {h}, mapping, o);
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(batch.error.empty()) << batch.error;
  ASSERT_EQ(batch.replays.size(), 1U);
  const ReplayedEpisode& r = batch.replays[0];
  std::printf(
      "replay: %zu ticks (%.1f s of episode) in %.0f ms wall, robot and recorder included\n",
      r.ticks, r.duration_s, wall_ms);
  EXPECT_EQ(r.end, ReplayEnd::Complete);
  EXPECT_EQ(r.human_samples, 2000U);
  EXPECT_EQ(r.ticks, 2000U);  // samples at 0..1999 ms: one robot tick each
  EXPECT_EQ(batch.complete_replay_uids(), std::vector<std::string>{r.replay_uid});

  const auto rec = catalog_.get_episode(r.replay_uid);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->kind, EpisodeKind::RobotReplay);
  EXPECT_EQ(rec->status, EpisodeStatus::Complete);
  EXPECT_EQ(rec->task, "screw_driving");
  EXPECT_EQ(rec->object, "rigid_block");
  EXPECT_EQ(rec->operator_name, "alice");
  EXPECT_EQ(rec->mapping_uid, "poly-identity");
  EXPECT_EQ(rec->session_uid, batch.session_uid);
  ASSERT_TRUE(rec->ended_ns);
  EXPECT_EQ(*rec->ended_ns - rec->started_ns, 2'000'000'000);
  const auto link = catalog_.source_of(r.replay_uid);
  ASSERT_TRUE(link);
  EXPECT_EQ(link->human_uid, h);
  EXPECT_EQ(link->mapping_uid, "poly-identity");
  EXPECT_EQ(recording_rows(), 0U);

  const EpisodeReader reader = EpisodeReader::open(folder_of(r.replay_uid) / kEpisodeFile);
  const EpisodeHeader& header = reader.header().header;
  EXPECT_EQ(header.kind, "robot_replay");
  EXPECT_EQ(header.mapping_uid, "poly-identity");
  EXPECT_EQ(header.extra.at("source_episode_uid"), h);
  EXPECT_EQ(header.extra.at("mapping_kind"), "polynomial");
  EXPECT_EQ(header.extra.at("sim_object"), "rigid_block");
  for (const char* s : {"robot_encoders", "robot_commands", "robot_joint_state"})
    EXPECT_EQ(reader.stream(s).rows, 2000U) << s;
  const TimeNs origin = std::stoll(header.extra.at("replay_origin_host_ns"));
  EXPECT_EQ(reader.stream("robot_commands").first_t_host_ns, origin);
  EXPECT_EQ(reader.stream("robot_commands").last_t_host_ns, origin + 1'999'000'000);
  EXPECT_EQ(reader.stream("robot_encoders").first_t_host_ns, origin + 1'000'000);

  // Progress: the batch starts at 0, grows, ends at 1 with the new replay reported once.
  ASSERT_GE(updates.size(), 3U);
  EXPECT_EQ(updates.front().fraction, 0.0);
  EXPECT_EQ(updates.front().human_uid, h);
  EXPECT_EQ(updates.back().fraction, 1.0);
  EXPECT_EQ(updates.back().episodes_done, 1U);
  EXPECT_EQ(updates.back().replay_uid, r.replay_uid);
  for (std::size_t i = 1; i < updates.size(); ++i)
    EXPECT_GE(updates[i].fraction, updates[i - 1].fraction);

  // D_map on one clock: the robot follows the human's encoders through q = e.
  PairingOptions po;
  const PairedDataset d =
      build_paired_dataset(folder_of(h) / kEpisodeFile, folder_of(r.replay_uid) / kEpisodeFile, po);
  EXPECT_EQ(d.rows(), 1999U);  // t = 0 has no robot measurement yet (the first is at 1 ms)
  EXPECT_EQ(d.skipped_rows, 1U);
  EXPECT_EQ(d.h_h.cols, 20U * (po.history_length_k + 2));
  EXPECT_EQ(d.h_r.cols, d.h_h.cols);
  EXPECT_EQ(d.e_h.rows, d.rows());
  EXPECT_EQ(d.q_r.rows, d.rows());
  double q_err = 0.0;
  double e_err = 0.0;
  for (std::size_t i = 0; i < d.rows(); ++i)
    for (std::size_t j = 0; j < 20; ++j) {
      q_err += std::pow(double(d.q_r.at(i, j)) - d.e_h.at(i, j), 2);
      e_err += std::pow(double(d.e_r.at(i, j)) - d.e_h.at(i, j), 2);
    }
  q_err = std::sqrt(q_err / double(d.rows() * 20));
  e_err = std::sqrt(e_err / double(d.rows() * 20));
  std::printf("replay: command RMSE %.5f rad, robot encoder vs human RMSE %.5f rad\n", q_err,
              e_err);
  EXPECT_LT(q_err, 0.01);  // identity mapping; the guard only bounds the step
  EXPECT_LT(e_err, 0.1);
}

TEST_F(PairedReplay, ALearnedMappingReplaysASlowerStreamHoldingItsLatestCommand) {
  HumanEpisodeSpec spec;
  spec.rate_hz = 250.0;
  spec.object = "";  // no object: free space
  spec.task = "";
  const std::string h = human(spec);
  const auto folder = dir_.path() / "mappings" / "f0-tiny";
  test::write_tiny_artifact(folder, kDefaultReplayHistoryK);
  ReplayMapping mapping =
      ReplayMapping::load({ReplayMappingKind::Learned, folder}, kDefaultReplayHistoryK);
  EXPECT_EQ(mapping.uid(), "f0-tiny");
  const PairedReplayBatch batch = replay_human_episodes(root_, catalog_, {h}, mapping);
  ASSERT_TRUE(batch.error.empty()) << batch.error;
  const ReplayedEpisode& r = batch.replays.at(0);
  EXPECT_EQ(r.human_samples, 500U);
  EXPECT_EQ(r.ticks, 1997U);  // last sample at 1.996 s
  const EpisodeReader reader = EpisodeReader::open(folder_of(r.replay_uid) / kEpisodeFile);
  EXPECT_EQ(reader.header().header.extra.at("sim_object"), "free_space");
  EXPECT_EQ(reader.header().header.extra.at("mapping_kind"), "learned");
  EXPECT_EQ(catalog_.get_episode(r.replay_uid)->mapping_uid, "f0-tiny");
  const PairedDataset d =
      build_paired_dataset(folder_of(h) / kEpisodeFile, folder_of(r.replay_uid) / kEpisodeFile);
  EXPECT_EQ(d.rows(), 499U);
}

TEST_F(PairedReplay, CancelStopsAfterTheCurrentTickAndBinsThePartialReplay) {
  const std::string a = human();
  const std::string b = human();
  ReplayMapping mapping = polynomial();
  CancelSource cancel;
  PairedReplayOptions o;
  o.cancel = cancel.token();
  o.progress_every_ticks = 100;
  o.progress = [&](const PairedReplayProgress& p) {
    if (p.fraction > 0.2) cancel.cancel();  // part way through the first episode
  };
  const PairedReplayBatch batch = replay_human_episodes(root_, catalog_, {a, b}, mapping, o);
  EXPECT_TRUE(batch.cancelled);
  EXPECT_TRUE(batch.error.empty()) << batch.error;
  ASSERT_EQ(batch.replays.size(), 1U);  // b never started
  const ReplayedEpisode& r = batch.replays[0];
  EXPECT_EQ(r.end, ReplayEnd::Cancelled);
  EXPECT_EQ(r.status, EpisodeStatus::Recovered);
  EXPECT_GT(r.ticks, 0U);
  EXPECT_LT(r.ticks, 2000U);
  EXPECT_TRUE(batch.complete_replay_uids().empty());
  const auto rec = catalog_.get_episode(r.replay_uid);
  EXPECT_EQ(rec->status, EpisodeStatus::Discarded);
  EXPECT_EQ(rec->status_before_discard, EpisodeStatus::Recovered);
  EXPECT_NE(rec->notes.find("partial replay (cancelled"), std::string::npos) << rec->notes;
  EXPECT_EQ(*rec->ended_ns - rec->started_ns, static_cast<TimeNs>(r.ticks) * 1'000'000);
  EXPECT_EQ(catalog_.source_of(r.replay_uid)->human_uid, a);
  EXPECT_TRUE(catalog_.replays_of(b).empty());
  EXPECT_EQ(recording_rows(), 0U);
  // What was recorded is readable, and the dataset stops where the robot did.
  const EpisodeReader reader = EpisodeReader::open(folder_of(r.replay_uid) / kEpisodeFile);
  EXPECT_EQ(reader.stream("robot_encoders").rows, r.ticks);
  const PairedDataset d =
      build_paired_dataset(folder_of(a) / kEpisodeFile, folder_of(r.replay_uid) / kEpisodeFile);
  EXPECT_NEAR(double(d.rows()), double(r.ticks), 6.0);
}

TEST_F(PairedReplay, RefusesBadSourcesBeforeRecordingAnything) {
  const std::string h = human();
  HumanEpisodeSpec babble;
  babble.kind = EpisodeKind::Babbling;
  babble.task = "";
  const std::string b = human(babble);
  ReplayMapping mapping = polynomial();
  const std::size_t episodes_before = catalog_.count_episodes();
  const std::size_t sessions_before = catalog_.sessions().size();
  const auto expect_refused = [&](const std::vector<std::string>& uids, const std::string& words) {
    try {
      replay_human_episodes(root_, catalog_, uids, mapping);
      ADD_FAILURE() << "accepted " << uids.size() << " uids";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_refused({"ep-nope"}, "no episode 'ep-nope'");
  expect_refused({h, b}, "'" + b + "' is a babbling episode");
  expect_refused({h, h}, "listed twice");
  expect_refused({}, "no human episodes");
  catalog_.discard(h);
  expect_refused({h}, "restore it from the bin");
  EXPECT_EQ(catalog_.count_episodes(), episodes_before - 1);  // h is in the bin, not counted
  EXPECT_EQ(catalog_.sessions().size(), sessions_before);
  EXPECT_EQ(recording_rows(), 0U);
}

TEST_F(PairedReplay, AMissingFileMidBatchKeepsTheEarlierReplays) {
  const std::string a = human();
  const std::string b = human();
  std::filesystem::remove(folder_of(b) / kEpisodeFile);
  ReplayMapping mapping = polynomial();
  const PairedReplayBatch batch = replay_human_episodes(root_, catalog_, {a, b}, mapping);
  EXPECT_NE(batch.error.find("episode '" + b + "'"), std::string::npos) << batch.error;
  ASSERT_EQ(batch.replays.size(), 1U);
  EXPECT_EQ(batch.replays[0].end, ReplayEnd::Complete);
  EXPECT_EQ(catalog_.get_episode(batch.replays[0].replay_uid)->status, EpisodeStatus::Complete);
  EXPECT_EQ(catalog_.replays_of(a).size(), 1U);
  EXPECT_EQ(recording_rows(), 0U);
}

TEST_F(PairedReplay, RefusesAMappingBuiltForAnotherK) {
  const auto folder = dir_.path() / "mappings" / "f0-k2";
  test::write_tiny_artifact(folder, 2);
  try {
    ReplayMapping::load({ReplayMappingKind::Learned, folder}, kDefaultReplayHistoryK);
    FAIL() << "a K=2 model loaded for K=4";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("K=2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("metadata.json"), std::string::npos) << e.what();
  }
  // Loaded for its own K, it still does not fit a rig that builds K=4.
  ReplayMapping k2 = ReplayMapping::load({ReplayMappingKind::Learned, folder}, 2);
  const std::string h = human();
  EXPECT_THROW(replay_human_episodes(root_, catalog_, {h}, k2), ConfigError);
  EXPECT_THROW(ReplayMapping::load({ReplayMappingKind::Learned, dir_.path() / "nowhere"}, 4),
               IoError);
  const auto bad_json = dir_.path() / "bad.json";
  std::ofstream(bad_json) << "{not json";
  EXPECT_THROW(ReplayMapping::load({ReplayMappingKind::Polynomial, bad_json}, 4), FormatError);
}

// Alignment on synthetic streams with known times.
TimedJointStream stream_at(const std::vector<TimeNs>& t_ns, double offset = 0.0) {
  TimedJointStream s;
  for (std::size_t i = 0; i < t_ns.size(); ++i) {
    s.t_rel_ns.push_back(t_ns[i]);
    JointVector v{};
    v.fill(offset + static_cast<double>(i));
    s.value_rad.push_back(v);
  }
  return s;
}

TEST(PairedDataset, PicksThePreviousOrNearestRobotRow) {
  const auto human = stream_at({0, 1'000'000, 2'000'000, 3'000'000, 20'000'000});
  // Robot rows at 0.4, 1.9, 2.1 ms: value = index.
  const auto robot = stream_at({400'000, 1'900'000, 2'100'000});
  PairingOptions o;
  o.history_length_k = 2;
  const PairedDataset prev = pair_streams(human, robot, robot, o);
  // t=0: no row at or before; t=20 ms: the last row is 17.9 ms away (> 5 ms).
  ASSERT_EQ(prev.rows(), 3U);
  EXPECT_EQ(prev.skipped_rows, 2U);
  EXPECT_DOUBLE_EQ(prev.t_s[0], 0.001);
  EXPECT_FLOAT_EQ(prev.q_r.at(0, 0), 0.0f);  // 1 ms -> row at 0.4 ms
  EXPECT_FLOAT_EQ(prev.q_r.at(1, 0), 1.0f);  // 2 ms -> 1.9 ms
  EXPECT_FLOAT_EQ(prev.q_r.at(2, 0), 2.0f);  // 3 ms -> 2.1 ms
  EXPECT_FLOAT_EQ(prev.e_h.at(0, 3), 1.0f);  // the human sample itself
  EXPECT_EQ(prev.h_h.cols, 20U * 4);

  o.rule = AlignmentRule::Nearest;
  const PairedDataset near = pair_streams(human, robot, robot, o);
  ASSERT_EQ(near.rows(), 4U);                // t=0 now pairs with 0.4 ms
  EXPECT_FLOAT_EQ(near.q_r.at(0, 0), 0.0f);  // 0 -> 0.4 ms
  EXPECT_FLOAT_EQ(near.q_r.at(1, 0), 0.0f);  // 1 ms -> 0.4 ms (0.6 away; 1.9 ms is 0.9)
  EXPECT_FLOAT_EQ(near.q_r.at(2, 0), 1.0f);  // 2 ms: 1.9 and 2.1 tie -> the earlier
  EXPECT_FLOAT_EQ(near.q_r.at(3, 0), 2.0f);
  o.max_offset_ns = 100'000'000;
  const PairedDataset wide = pair_streams(human, robot, robot, o);
  EXPECT_EQ(wide.rows(), 5U);
  EXPECT_FLOAT_EQ(wide.e_r.at(4, 0), 2.0f);  // 20 ms -> the last row
  EXPECT_THROW(pair_streams(human, TimedJointStream{}, robot, o), ConfigError);
  o.history_length_k = 0;
  EXPECT_THROW(pair_streams(human, robot, robot, o), ConfigError);
}

TEST_F(PairedReplay, TheDatasetRefusesAnEpisodeThatIsNotItsReplay) {
  const std::string a = human();
  const std::string b = human();
  ReplayMapping mapping = polynomial();
  const PairedReplayBatch batch = replay_human_episodes(root_, catalog_, {a}, mapping);
  ASSERT_TRUE(batch.error.empty()) << batch.error;
  const auto replay = folder_of(batch.replays.at(0).replay_uid) / kEpisodeFile;
  EXPECT_THROW(build_paired_dataset(folder_of(b) / kEpisodeFile, replay), ConfigError);
  EXPECT_THROW(build_paired_dataset(folder_of(a) / kEpisodeFile, folder_of(b) / kEpisodeFile),
               FormatError);
}

}  // namespace
