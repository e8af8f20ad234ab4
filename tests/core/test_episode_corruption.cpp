// Damaged and foreign files: truncations, single-bit flips, files from other
// tools. Every outcome must be a FormatError naming the file, or data that
// is exactly the original; never a crash, a leak or silently wrong data.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/episode/episode_recovery.hpp"
#include "core/errors.hpp"
#include "tests/core/test_episode_support.hpp"

namespace seedumi {
namespace {

using test::TempDir;

std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(SEEDUMI_SOURCE_DIR) / "tests" / "core" / "data" / name;
}

std::size_t open_descriptor_count() {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    ++count;
  }
  return count;
}

enum class Outcome { Intact = 0, Detected, Undetected };

Outcome open_and_read_all(const std::filesystem::path& file, ReadMode mode,
                          const test::Snapshot& original) {
  try {
    const auto reader = EpisodeReader::open(file, mode);
    const test::Snapshot seen = test::snapshot(reader);
    for (const auto& info : reader.streams()) {
      if (!info.problem.empty()) throw FormatError(file.string() + ": " + info.problem);
      reader.row_at_or_before(info.schema.name, info.last_t_host_ns, TimeBase::Host);
    }
    return seen == original ? Outcome::Intact : Outcome::Undetected;
  } catch (const FormatError& e) {
    EXPECT_TRUE(test::starts_with(e.what(), file.string() + ": ")) << e.what();
    return Outcome::Detected;
  }
}

class EpisodeCorruption : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto file = dir_ / "original.h5";
    test::write_standard_episode(file, 16);  // small chunks: many chunks to hit
    bytes_ = test::read_file_bytes(file);
    original_ = test::snapshot(EpisodeReader::open(file));
  }

  // Each trial gets its own file name so no state can carry over between trials.
  Outcome trial(const std::vector<char>& damaged, ReadMode mode, const std::string& label) {
    const auto file = dir_ / ("trial-" + std::to_string(trial_++) + ".h5");
    test::write_file_bytes(file, damaged);
    const std::size_t descriptors = open_descriptor_count();
    const Outcome outcome = open_and_read_all(file, mode, original_);
    EXPECT_EQ(open_descriptor_count(), descriptors) << label << ": a file handle leaked";
    EXPECT_NE(outcome, Outcome::Undetected) << label << ": changed data was not detected";
    std::filesystem::remove(file);
    return outcome;
  }

  TempDir dir_;
  std::vector<char> bytes_;
  test::Snapshot original_;
  int trial_ = 0;
};

TEST_F(EpisodeCorruption, EveryTruncationIsDetected) {
  std::vector<std::size_t> lengths = {0, 1, 7, 8, 9, 47, 48, 100, 511, 512, 1000};
  for (std::size_t k = 1; k < 100; ++k) lengths.push_back(bytes_.size() * k / 100);
  lengths.push_back(bytes_.size() - 8);
  lengths.push_back(bytes_.size() - 1);
  for (const std::size_t length : lengths) {
    const std::vector<char> damaged(bytes_.begin(),
                                    bytes_.begin() + static_cast<std::ptrdiff_t>(length));
    const std::string label =
        "truncated to " + std::to_string(length) + " of " + std::to_string(bytes_.size());
    EXPECT_EQ(trial(damaged, ReadMode::Closed, label), Outcome::Detected) << label;
  }
}

TEST_F(EpisodeCorruption, SingleBitFlipsAreDetectedOrHarmless) {
  std::mt19937_64 rng(424242);
  std::uniform_int_distribution<std::size_t> offset(0, bytes_.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  std::map<std::pair<ReadMode, Outcome>, int> tally;
  for (int i = 0; i < 300; ++i) {
    std::vector<char> damaged = bytes_;
    const std::size_t at = offset(rng);
    const int which = bit(rng);
    damaged[at] = static_cast<char>(damaged[at] ^ (1 << which));
    for (const ReadMode mode : {ReadMode::Closed, ReadMode::Swmr}) {
      const std::string label = "bit " + std::to_string(which) + " of byte " + std::to_string(at) +
                                (mode == ReadMode::Swmr ? " (swmr)" : " (closed)");
      ++tally[{mode, trial(damaged, mode, label)}];
    }
  }
  for (const auto& [key, count] : tally) {
    std::printf("{\"flips\":\"%s\",\"mode\":\"%s\",\"count\":%d}\n",
                key.second == Outcome::Intact     ? "intact"
                : key.second == Outcome::Detected ? "detected"
                                                  : "undetected",
                key.first == ReadMode::Swmr ? "swmr" : "closed", count);
  }
  EXPECT_GT((tally[{ReadMode::Closed, Outcome::Detected}]), 0);
}

// The file a crash leaves behind, damaged as well: recovery must either refuse
// it (FormatError) or recover, per stream, an exact prefix of what was flushed.
TEST(EpisodeCorruptionOfStagedFiles, RecoveryYieldsExactPrefixesOrFormatError) {
  TempDir dir;
  const auto staged = dir / "staged.h5";
  test::make_staged_file(staged, 500);
  const auto bytes = test::read_file_bytes(staged);
  std::mt19937_64 rng(777);
  std::uniform_int_distribution<std::size_t> offset(0, bytes.size() - 1);
  int refused = 0;
  int shortened = 0;
  int whole = 0;
  for (int i = 0; i < 120; ++i) {
    const std::size_t at = offset(rng);
    const int bit = static_cast<int>(rng() % 8);
    SCOPED_TRACE("bit " + std::to_string(bit) + " of byte " + std::to_string(at));
    std::vector<char> damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ (1 << bit));
    const auto input = dir / ("staged-" + std::to_string(i) + ".h5");
    const auto output = dir / ("recovered-" + std::to_string(i) + ".h5");
    test::write_file_bytes(input, damaged);
    const std::size_t descriptors = open_descriptor_count();
    try {
      const RecoveryReport report = recover_episode_file(input, output);
      const auto reader = EpisodeReader::open(output);
      ASSERT_EQ(reader.streams().size(), 2u);
      const std::size_t encoders = reader.streams()[0].rows;
      const std::size_t events = reader.streams()[1].rows;
      ASSERT_LE(encoders, 500u);
      ASSERT_LE(events, 3u);
      const auto rows = reader.read_encoders("human_encoders", 0, encoders);
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const auto e = test::encoder_sample(r);
        ASSERT_EQ(rows[r].t.host_ns, e.t.host_ns) << "row " << r;
        ASSERT_EQ(rows[r].t.device_ns, e.t.device_ns) << "row " << r;
        ASSERT_EQ(rows[r].seq, e.seq) << "row " << r;
        ASSERT_EQ(rows[r].angle_rad, e.angle_rad) << "row " << r;
        ASSERT_EQ(rows[r].error_flags, e.error_flags) << "row " << r;
      }
      const auto texts = reader.read_events("events", 0, events);
      for (std::size_t r = 0; r < texts.size(); ++r) {
        ASSERT_EQ(texts[r].text, test::kept_text(test::event_sample(r).text));
      }
      (encoders == 500 && events == 3 ? whole : shortened) += 1;
      EXPECT_EQ(report.rows_recovered(), encoders + events);
    } catch (const FormatError& e) {
      EXPECT_TRUE(test::starts_with(e.what(), input.string() + ": ")) << e.what();
      ++refused;
    }
    EXPECT_EQ(open_descriptor_count(), descriptors) << "a file handle leaked";
    std::filesystem::remove(input);
    std::filesystem::remove(output);
  }
  std::printf(
      "{\"staged_flips\":120,\"recovered_whole\":%d,\"recovered_prefix\":%d,"
      "\"refused\":%d}\n",
      whole, shortened, refused);
}

TEST(EpisodeForeignFiles, EmptyFile) {
  TempDir dir;
  const auto file = dir / "empty.h5";
  std::ofstream{file};
  try {
    EpisodeReader::open(file);
    FAIL() << "empty file opened";
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": empty file (0 bytes), not an episode");
  }
}

TEST(EpisodeForeignFiles, TextFileRenamedH5) {
  TempDir dir;
  const auto file = dir / "notes.h5";
  std::ofstream(file) << "episode 12: good grasp\n";
  try {
    EpisodeReader::open(file, ReadMode::Swmr);
    FAIL() << "text file opened";
  } catch (const FormatError& e) {
    EXPECT_TRUE(test::starts_with(e.what(), file.string() + ": not an HDF5 file")) << e.what();
  }
}

void expect_format_error(const std::filesystem::path& file, const std::string& needle) {
  try {
    EpisodeReader::open(file);
    ADD_FAILURE() << file << " opened";
  } catch (const FormatError& e) {
    EXPECT_TRUE(test::starts_with(e.what(), file.string() + ": ")) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(EpisodeForeignFiles, HdfFilesOfOtherToolsAndOtherVersions) {
  expect_format_error(fixture("foreign_plain.h5"), "without a 'format' attribute");
  expect_format_error(fixture("foreign_format.h5"), "format is 'other-tool'");
  expect_format_error(fixture("episode_newer_version.h5"), "format_version 2 is not supported");
  expect_format_error(fixture("episode_missing_stream.h5"),
                      "stream 'wrist_pose' is listed but its group /streams/wrist_pose is missing");
  expect_format_error(fixture("episode_missing_column.h5"), "stream 'events' lacks column 'text'");
}

TEST(EpisodeForeignFiles, SignatureOnlyIsNotAnEpisode) {
  TempDir dir;
  const auto file = dir / "signature.h5";
  test::write_file_bytes(file, {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'});
  expect_format_error(file, "cannot open as HDF5");
}

// Written with h5py from docs/EPISODE_FORMAT.md alone: the format is implementable.
TEST(EpisodeForeignFiles, EpisodeWrittenByH5pyFromTheSpecReads) {
  const auto reader = EpisodeReader::open(fixture("episode_by_h5py.h5"));
  EXPECT_EQ(reader.header().header.episode_uid, "py-0001");
  EXPECT_EQ(reader.header().header.operator_name, "Grace");
  EXPECT_EQ(reader.header().header.extra.at("written_by"), "h5py");
  EXPECT_EQ(reader.header().header.joint_names.size(), 20u);
  EXPECT_EQ(reader.header().status, kStatusComplete);
  ASSERT_TRUE(reader.header().footer.has_value());
  EXPECT_EQ(reader.header().footer->end_monotonic_ns, 6'000'000'000);
  const auto events = reader.read_events("events", 0, 2);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].text, "start");
  EXPECT_EQ(events[1].kind, EventKind::Stop);
  EXPECT_EQ(events[1].t.host_ns, 5'900'000'000);
  const auto poses = reader.read_poses("wrist_pose", 0, 3);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_EQ(poses[2].position_m, (std::array<double, 3>{6.0, 7.0, 8.0}));
  EXPECT_EQ(poses[1].tracker_confidence, 2u);
  const StreamInfo& pose = reader.stream("wrist_pose");
  EXPECT_EQ(pose.schema.chunk_rows, 16u);
  ASSERT_TRUE(pose.counters.has_value());
  EXPECT_EQ(pose.counters->dropped, 1u);
  EXPECT_DOUBLE_EQ(pose.measured_rate_hz, 200.0);
  EXPECT_EQ(reader.row_at_or_before("wrist_pose", 5'007'000'000, TimeBase::Host), 1u);
  EXPECT_EQ(reader.row_at_or_before("wrist_pose", 25, TimeBase::Device), 1u);
}

}  // namespace
}  // namespace seedumi
