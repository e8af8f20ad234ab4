#pragma once
// Records episodes with known content for the review tests (core and widgets):
// through the real recording controller, catalog and recorder, fed by the
// paced synthetic feed. Frame i is flat grey of level frame_level(i), so a
// test can tell from the decoded pixels which frame it got.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "core/catalog/catalog.hpp"
#include "core/recorder/recording_controller.hpp"
#include "core/review/paced_feed.hpp"
#include "core/storage/episode_store.hpp"
#include "core/stream/stream_hub.hpp"
#include "core/time/clock.hpp"

namespace seedumi::test {

inline std::uint8_t frame_level(std::int64_t frame_index) {
  return static_cast<std::uint8_t>(16 + (frame_index % 28) * 8);
}

inline double mean_level(const std::vector<std::uint8_t>& bgr) {
  double sum = 0.0;
  for (std::uint8_t v : bgr) sum += v;
  return bgr.empty() ? 0.0 : sum / double(bgr.size());
}

// When record() stops the episode. The feed delivers its samples (stamped at
// their real rate) faster than real time, so stopping once they are fed
// makes the catalog's started..ended (wall clock) shorter than the samples'
// span. AtLastSample waits until the clock reaches the last sample, as in a
// real recording, so catalog times such as markers fit the whole episode.
enum class StopTime : std::uint8_t { WhenFed = 0, AtLastSample };

class ReviewDataRoot {
 public:
  // Small frames by default: fast to encode.
  explicit ReviewDataRoot(const std::filesystem::path& root, int frame_size = 64,
                          StopTime stop = StopTime::WhenFed)
      : frame_size_(frame_size),
        stop_(stop),
        store_(DataRoot(root)),
        catalog_(std::make_unique<Catalog>(store_.root().catalog_path())),
        controller_(std::make_unique<RecordingController>(
            store_, *catalog_, hub_, options(frame_size), "review-test", "paced")) {}

  static RecorderOptions options(int frame_size) {
    RecorderOptions o;
    o.video_config.width = frame_size;
    o.video_config.height = frame_size;
    return o;
  }

  // Records one episode of `seconds` and returns its uid. painter: empty
  // gives the flat frames of known level described above.
  std::string record(double seconds, EpisodeKind kind = EpisodeKind::HumanDemo,
                     std::vector<TimeNs> marks = {}, FramePainter painter = {}) {
    EpisodeRequest request;
    request.kind = kind;
    const std::string uid = controller_->start_episode(request);
    PacedFeedSpec spec;
    spec.duration_ns = static_cast<TimeNs>(seconds * 1e9);
    spec.width = frame_size_;
    spec.height = frame_size_;
    spec.mark_offsets_ns = std::move(marks);
    spec.painter =
        painter ? std::move(painter)
                : [](std::uint8_t* bgr, int w, int h, std::int64_t index, double) {
                    std::memset(bgr, frame_level(index), std::size_t(w) * std::size_t(h) * 3);
                  };
    // The controller anchors the episode at start; the feed starts a little after it.
    const TimeNs feed_start_ns = controller_->current_started_monotonic_ns() + kFeedDelayNs;
    feed_paced_episode(hub_, feed_start_ns, spec);
    if (stop_ == StopTime::AtLastSample) {
      const TimeNs left_ns = feed_start_ns + spec.duration_ns - monotonic_now_ns();
      if (left_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(left_ns));
    }
    controller_->stop_episode();
    return uid;
  }

  static constexpr TimeNs kFeedDelayNs = 1'000'000;  // 1 ms
  Catalog& catalog() { return *catalog_; }
  const std::filesystem::path& path() const { return store_.root().path(); }
  std::filesystem::path folder(const std::string& uid) const {
    return store_.root().path() / catalog_->get_episode(uid)->relative_path;
  }

 private:
  int frame_size_;
  StopTime stop_;
  StreamHub hub_;
  EpisodeStore store_;
  std::unique_ptr<Catalog> catalog_;
  std::unique_ptr<RecordingController> controller_;
};

}  // namespace seedumi::test
