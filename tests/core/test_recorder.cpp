// The recorder on its own: back-pressure, exact drop counts, clean stop.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "core/episode/episode_reader.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / ("seedumi-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

EpisodeHeader header(const std::string& uid) {
  EpisodeHeader h;
  h.episode_uid = uid;
  h.session_uid = "ss-test";
  h.kind = "human_demo";
  h.rig = "test";
  h.start_anchor = ClockAnchor::now();
  return h;
}

EncoderSample encoder(std::uint32_t seq) {
  EncoderSample s;
  s.t = {TimeNs(seq) * kNsPerMs, monotonic_now_ns()};
  s.seq = seq;
  s.angle_rad[0] = 0.001 * seq;
  return s;
}

// A gate the writer waits at: a disk that does not answer.
class Gate {
 public:
  void wait() {
    std::unique_lock lock(m_);
    ++waiters_;
    cv_.notify_all();
    cv_.wait(lock, [&] { return open_; });
  }
  void wait_for_waiter() {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return waiters_ > 0; });
  }
  void open() {
    std::lock_guard lock(m_);
    open_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
  int waiters_ = 0;
};

}  // namespace

TEST(Recorder, SlowWriterCountsDropsExactlyAndNeverBlocksCapture) {
  const auto dir = fresh_dir("slow");
  Gate gate;
  RecorderOptions options;
  options.encoder_queue_rows = 64;
  options.video = VideoMode::Off;
  options.table_writer_pacer = [&] { gate.wait(); };
  Recorder recorder(dir, header("ep-slow"), options);
  gate.wait_for_waiter();  // the writer is stalled before its first drain

  // If try_push ever waited for the writer this loop would never finish.
  constexpr std::uint32_t kOffered = 10000;
  for (std::uint32_t i = 0; i < kOffered; ++i) recorder.on_encoders(EncoderSide::Human, encoder(i));
  const auto during = recorder.counters(StreamKind::HumanEncoders);
  EXPECT_EQ(during.received, kOffered);
  EXPECT_EQ(during.dropped, kOffered - 64);
  EXPECT_EQ(during.queue_depth, 64u);
  EXPECT_EQ(during.written, 0u);

  gate.open();
  const auto footer = recorder.stop();
  const auto after = recorder.counters(StreamKind::HumanEncoders);
  EXPECT_EQ(after.written, 64u);
  EXPECT_EQ(after.received, after.written + after.dropped);

  const auto reader = EpisodeReader::open(dir / kEpisodeFile);
  const auto& s = reader.stream("human_encoders");
  ASSERT_EQ(s.rows, 64u);
  ASSERT_TRUE(s.counters.has_value());
  EXPECT_EQ(s.counters->dropped, kOffered - 64);
  // The first 64 samples were kept, in order.
  const auto rows = reader.read_encoders("human_encoders", 0, 64);
  for (std::uint32_t i = 0; i < 64; ++i) EXPECT_EQ(rows[i].seq, i);
  EXPECT_EQ(footer.status, "complete");
  fs::remove_all(dir);
}

TEST(Recorder, EveryStreamLandsInTheFileWithItsTimestamps) {
  const auto dir = fresh_dir("all");
  RecorderOptions options;
  options.video_config.width = 64;
  options.video_config.height = 48;
  Recorder recorder(dir, header("ep-all"), options);
  for (std::uint32_t i = 0; i < 300; ++i) {
    recorder.on_encoders(EncoderSide::Human, encoder(i));
    recorder.on_encoders(EncoderSide::Robot, encoder(i));
    JointCommandSample c;
    c.t = {kNoDeviceTime, TimeNs(i) * kNsPerMs};
    recorder.on_command(c);
    JointStateSample js;
    js.t = {TimeNs(i), TimeNs(i) * kNsPerMs};
    js.effort_nm[3] = 0.5;
    recorder.on_joint_state(js);
    if (i % 5 == 0) {
      PoseSample p;
      p.t = {TimeNs(i), TimeNs(i) * kNsPerMs};
      recorder.on_pose(p);
    }
    if (i % 33 == 0) {
      FrameSample f;
      f.t = {TimeNs(i), TimeNs(i) * kNsPerMs};
      f.frame_index = i / 33;
      f.width = 64;
      f.height = 48;
      f.bgr = std::make_shared<std::vector<std::uint8_t>>(64 * 48 * 3, std::uint8_t(i));
      recorder.on_frame(f);
    }
  }
  EventSample e;
  e.kind = EventKind::Mark;
  e.text = "contact";
  e.t = {kNoDeviceTime, 42};
  recorder.on_event(e);
  recorder.stop();

  const auto reader = EpisodeReader::open(dir / kEpisodeFile);
  EXPECT_EQ(reader.stream("human_encoders").rows, 300u);
  EXPECT_EQ(reader.stream("robot_encoders").rows, 300u);
  EXPECT_EQ(reader.stream("robot_commands").rows, 300u);
  EXPECT_EQ(reader.stream("robot_joint_state").rows, 300u);
  EXPECT_EQ(reader.stream("wrist_pose").rows, 60u);
  EXPECT_EQ(reader.stream("fisheye").rows, 10u);
  EXPECT_EQ(reader.stream("events").rows, 1u);
  EXPECT_EQ(reader.read_events("events", 0, 1)[0].text, "contact");
  const auto frames = reader.read_frames("fisheye", 0, 10);
  EXPECT_EQ(frames[3].frame_index, 3);
  EXPECT_EQ(frames[0].video_pts_us, 0);
  EXPECT_EQ(frames[1].video_pts_us, 33000);  // real time, not frame_index / fps
  EXPECT_TRUE(fs::exists(dir / kVideoFile));
  fs::remove_all(dir);
}
