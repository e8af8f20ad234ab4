// The four dataset formats behind one sink interface (export_sinks.hpp). Keys and layouts follow
// what each trainer's loader reads (docs/EXPORT.md): LeRobot v3.0, ACT episode_{i}.hdf5,
// robomimic's one file with masks, Diffusion Policy's zarr ReplayBuffer.
#include "app/pipelines/export/export_sinks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <system_error>

#include "core/errors.hpp"
#include "core/export/act_hdf5_writer.hpp"
#include "core/export/lerobot_writer.hpp"
#include "core/export/robomimic_writer.hpp"
#include "core/export/zarr_writer.hpp"
#include "opencv2/imgcodecs.hpp"

namespace seedumi::export_detail {
namespace {

constexpr const char* kLeRobotImageKey = "observation.images.wrist";
constexpr const char* kCameraName = "wrist";  // ACT camera_names, robomimic and zarr keys below
constexpr int kZarrImageZstdLevel = 3;

std::vector<float> to_float(const std::vector<double>& v) {
  return std::vector<float>(v.begin(), v.end());
}

std::span<const std::uint8_t> image_of(const EpisodeSample& s) {
  return {s.observation.image_rgb.data(), s.observation.image_rgb.size()};
}

class LeRobotSink final : public DatasetSink {
 public:
  LeRobotSink(const std::filesystem::path& root, const SinkLayout& l)
      : writer_(root, layout(l),
                l.mode == SinkMode::Append ? lerobot::LeRobotOpenMode::Append
                                           : lerobot::LeRobotOpenMode::Create) {}
  void begin_episode(const EpisodeMeta& e) override { writer_.begin_episode(e.task); }
  void append(const EpisodeSample& s) override {
    const std::vector<float> state = to_float(s.observation.state());
    const std::vector<float> action = to_float(s.action.values);
    const std::array<std::span<const std::uint8_t>, 1> images{image_of(s)};
    writer_.append_frame(state, action, images, s.timestamp_s);
  }
  void end_episode() override { writer_.end_episode(); }
  void close() override { writer_.close(); }

 private:
  static lerobot::LeRobotLayout layout(const SinkLayout& l) {
    const double fps = l.sample.fps;
    if (std::abs(fps - std::round(fps)) > 1e-9)
      throw ConfigError("LeRobot datasets need a whole fps; got " + std::to_string(fps));
    lerobot::LeRobotLayout out;
    out.fps = static_cast<int>(std::lround(fps));
    out.robot_type = l.robot_type;
    out.vectors = {{lerobot::kStateKey, l.state_names}, {lerobot::kActionKey, l.action_names}};
    out.videos = {{kLeRobotImageKey, l.sample.image_height, l.sample.image_width}};
    out.tasks = l.tasks;
    return out;
  }
  lerobot::LeRobotWriter writer_;
};

class ActSink final : public DatasetSink {
 public:
  ActSink(const std::filesystem::path& root, const SinkLayout& l) : root_(root), layout_(l) {
    std::filesystem::create_directories(root_);
  }
  void begin_episode(const EpisodeMeta&) override {
    ActEpisodeLayout layout;
    layout.qpos_width = layout_.state_names.size();
    layout.action_width = layout_.action_names.size();
    layout.cameras = {{kCameraName, static_cast<std::size_t>(layout_.sample.image_height),
                       static_cast<std::size_t>(layout_.sample.image_width)}};
    // The sample contract aligns action t with observation t already (ActionTiming): the
    // loader's "real" mode would shift actions by one step more.
    layout.sim = true;
    if (layout_.act_jpeg_quality > 0) layout.image_storage = ActImageStorage::Jpeg;
    writer_.emplace(ActEpisodeWriter::episode_path(root_, next_index_++), layout);
  }
  void append(const EpisodeSample& s) override {
    const std::vector<double> qpos = s.observation.state();
    ActFrame f;
    f.qpos = qpos;
    f.action = s.action.values;
    if (layout_.act_jpeg_quality > 0) {
      encode_jpeg(s);
      f.images = {std::span<const std::uint8_t>(jpeg_)};
    } else {
      f.images = {image_of(s)};
    }
    writer_->append(f);
  }
  void end_episode() override {
    writer_->close();
    writer_.reset();
  }
  void close() override {}

 private:
  // act-plus-plus decodes with cv2.imdecode(row, 1), which returns the channels in the order
  // cv2.imencode was given them; ALOHA's recorder encodes its RGB arrays as they are. So the RGB
  // bytes go in unswapped and the trainer gets back the same RGB array the raw layout stores.
  void encode_jpeg(const EpisodeSample& s) {
    const std::vector<std::uint8_t>& rgb = s.observation.image_rgb;
    const cv::Mat image(layout_.sample.image_height, layout_.sample.image_width, CV_8UC3,
                        const_cast<std::uint8_t*>(rgb.data()));
    jpeg_.clear();
    if (!cv::imencode(".jpg", image, jpeg_, {cv::IMWRITE_JPEG_QUALITY, layout_.act_jpeg_quality}))
      throw IoError("ACT export: the JPEG encoder refused a " + std::to_string(image.cols) + "x" +
                    std::to_string(image.rows) + " frame");
  }

  std::filesystem::path root_;
  SinkLayout layout_;
  std::size_t next_index_ = 0;
  std::optional<ActEpisodeWriter> writer_;
  std::vector<std::uint8_t> jpeg_;
};

// robomimic rewards: 1 at the last step of a successful demo, else 0. The last step is known only
// at end_episode, so one step is held back.
class RobomimicSink final : public DatasetSink {
 public:
  RobomimicSink(const std::filesystem::path& root, const SinkLayout& l)
      : layout_(l), writer_(make(root, l)) {}
  void begin_episode(const EpisodeMeta& e) override {
    writer_.begin_demo();
    success_ = e.success.value_or(false);
    held_.reset();
  }
  void append(const EpisodeSample& s) override {
    if (held_) write(*held_, 0.0);
    held_ = s;
  }
  void end_episode() override {
    if (held_) write(*held_, success_ ? 1.0 : 0.0);
    held_.reset();
    writer_.end_demo();
  }
  void close() override {
    std::vector<std::string> demos = writer_.demos();
    std::vector<std::string> shuffled = demos;
    std::mt19937_64 rng(layout_.seed);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    std::size_t valid = static_cast<std::size_t>(
        std::lround(layout_.valid_fraction * static_cast<double>(demos.size())));
    if (layout_.valid_fraction > 0.0 && demos.size() >= 2) valid = std::max<std::size_t>(valid, 1);
    valid = std::min(valid, demos.size() - 1);  // robomimic trains on at least one demo
    std::vector<std::string> valid_demos(shuffled.begin(),
                                         shuffled.begin() + static_cast<std::ptrdiff_t>(valid));
    std::vector<std::string> train_demos;
    for (const auto& d : demos)
      if (std::find(valid_demos.begin(), valid_demos.end(), d) == valid_demos.end())
        train_demos.push_back(d);
    writer_.add_mask("train", train_demos);
    if (!valid_demos.empty()) writer_.add_mask("valid", valid_demos);
    writer_.close();
  }

 private:
  static RobomimicWriter make(const std::filesystem::path& root, const SinkLayout& l) {
    std::filesystem::create_directories(root);
    RobomimicLayout layout;
    layout.obs = {{"exo_encoders", RobomimicObsKey::Element::Float, {l.state_names.size()}},
                  {std::string(kCameraName) + "_image",
                   RobomimicObsKey::Element::UInt8,
                   {static_cast<std::size_t>(l.sample.image_height),
                    static_cast<std::size_t>(l.sample.image_width), 3}}};
    layout.action_width = l.action_names.size();
    return RobomimicWriter(root / "demos.hdf5", layout);
  }
  void write(const EpisodeSample& s, double reward) {
    const std::vector<double> state = s.observation.state();
    RobomimicStep step;
    step.obs = {std::span<const double>(state), image_of(s)};
    step.action = s.action.values;
    step.reward = reward;
    writer_.append_step(step);
  }
  SinkLayout layout_;
  RobomimicWriter writer_;
  bool success_ = false;
  std::optional<EpisodeSample> held_;
};

class ZarrSink final : public DatasetSink {
 public:
  // Append: the arrays must match the existing ones exactly (the writer refuses otherwise); the
  // trailing partial chunk of each is read back and rewritten (by rename) as it grows.
  ZarrSink(const std::filesystem::path& root, const SinkLayout& l)
      : writer_(l.mode == SinkMode::Append ? root : fresh(root), ZarrStoreKind::Directory,
                {l.mode == SinkMode::Append ? ZarrOpenMode::Append : ZarrOpenMode::Create}) {
    const auto h = static_cast<std::uint64_t>(l.sample.image_height);
    const auto w = static_cast<std::uint64_t>(l.sample.image_width);
    // UMI's keys; images one frame per chunk (what ReplayBuffer's image loaders expect),
    // compressed with zstd since Debian's numcodecs has no JpegXl.
    writer_.define_array(
        {"camera0_rgb", ZarrDtype::UInt8, {h, w, 3}, 1, ZarrCompressor::zstd(kZarrImageZstdLevel)});
    writer_.define_array(
        {"robot0_exo_encoders", ZarrDtype::Float32, {l.state_names.size()}, 1000, {}});
    writer_.define_array({"action", ZarrDtype::Float32, {l.action_names.size()}, 1000, {}});
    writer_.define_array({"timestamp", ZarrDtype::Float64, {}, 1000, {}});
  }
  void begin_episode(const EpisodeMeta&) override {}
  void append(const EpisodeSample& s) override {
    writer_.append_rows("camera0_rgb", image_of(s));
    const std::vector<float> state = to_float(s.observation.state());
    writer_.append_rows("robot0_exo_encoders", std::span<const float>(state));
    const std::vector<float> action = to_float(s.action.values);
    writer_.append_rows("action", std::span<const float>(action));
    const double t_s = static_cast<double>(s.t_ns) * 1e-9;  // the tick's real episode time
    writer_.append_rows("timestamp", std::span<const double>(&t_s, 1));
  }
  void end_episode() override { writer_.end_episode(); }
  void close() override { writer_.close(); }

 private:
  // The writer creates its root itself: an empty staging folder makes way for it.
  static const std::filesystem::path& fresh(const std::filesystem::path& root) {
    std::error_code ec;
    if (std::filesystem::is_directory(root, ec) && std::filesystem::is_empty(root, ec))
      std::filesystem::remove(root, ec);
    return root;
  }
  ZarrReplayBufferWriter writer_;
};

}  // namespace

std::unique_ptr<DatasetSink> make_sink(ExportFormat format, const std::filesystem::path& root,
                                       const SinkLayout& layout) {
  if (layout.mode == SinkMode::Append && format != ExportFormat::LeRobot &&
      format != ExportFormat::Zarr)
    throw ConfigError("appending is supported for lerobot and zarr datasets, not " +
                      std::string(export_format_name(format)));
  switch (format) {
    case ExportFormat::LeRobot:
      return std::make_unique<LeRobotSink>(root, layout);
    case ExportFormat::Act:
      return std::make_unique<ActSink>(root, layout);
    case ExportFormat::Robomimic:
      return std::make_unique<RobomimicSink>(root, layout);
    case ExportFormat::Zarr:
      return std::make_unique<ZarrSink>(root, layout);
  }
  throw ConfigError("unknown export format");
}

}  // namespace seedumi::export_detail
