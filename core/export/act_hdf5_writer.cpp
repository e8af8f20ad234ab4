#include "core/export/act_hdf5_writer.hpp"

#include <algorithm>
#include <set>

#include "core/errors.hpp"
#include "core/export/hdf5_export_support.hpp"

namespace seedumi {

namespace {

constexpr std::size_t kImageChannels = 3;
// compress_len is float32 (what act-plus-plus's tools store); a float32 holds
// every integer up to 2^24 exactly.
constexpr std::size_t kMaxJpegBytes = std::size_t{1} << 24;
// Padded JPEG rows are chunked (1, C) with C from the first frame: rows longer
// than C span two chunks, and deflate makes the zero padding nearly free.
constexpr std::size_t kJpegChunkAlignBytes = 4096;
constexpr int kJpegPaddingDeflateLevel = 1;

void validate_layout(const ActEpisodeLayout& layout) {
  if (layout.qpos_width == 0) throw ConfigError("ACT export: qpos_width must be at least 1");
  if (layout.action_width == 0) throw ConfigError("ACT export: action_width must be at least 1");
  if (layout.image_storage == ActImageStorage::Jpeg && layout.cameras.empty()) {
    throw ConfigError("ACT export: JPEG image storage needs at least one camera");
  }
  std::set<std::string> seen;
  for (const auto& camera : layout.cameras) {
    if (!h5x::valid_object_name(camera.name)) {
      throw ConfigError("ACT export: invalid camera name '" + camera.name +
                        "' (empty, '.' or contains '/')");
    }
    if (!seen.insert(camera.name).second) {
      throw ConfigError("ACT export: duplicate camera '" + camera.name + "'");
    }
    if (camera.height_px == 0 || camera.width_px == 0) {
      throw ConfigError("ACT export: camera '" + camera.name + "' has an empty image size");
    }
  }
}

void check_width(const char* what, std::size_t got, std::size_t want) {
  if (got != want) {
    throw ConfigError(std::string("ACT export: frame ") + what + " has " + std::to_string(got) +
                      " values, the layout says " + std::to_string(want));
  }
}

}  // namespace

struct ActEpisodeWriter::Impl final : h5x::ExportFile {
  Impl() : ExportFile("ACT episode writer") {}

  ActEpisodeLayout layout;
  h5x::GrowingDataset qpos;
  h5x::GrowingDataset qvel;
  h5x::GrowingDataset effort;
  h5x::GrowingDataset action;
  std::vector<h5x::GrowingDataset> images;  // created at the first frame for JPEG storage
  h5x::GrowingDataset compress_len;
  h5::Id images_group;
  std::vector<float> jpeg_lengths;  // one frame's column of compress_len
  std::vector<double> zeros;        // qvel when the caller has none
  std::size_t frames = 0;

  bool jpeg() const { return layout.image_storage == ActImageStorage::Jpeg; }

  void release_handles() noexcept override {
    for (auto* d : {&qpos, &qvel, &effort, &action, &compress_len}) d->release();
    for (auto& d : images) d.release();
    images_group.reset();
  }

  h5x::GrowingDataset vector_dataset(hid_t parent, const std::string& name, const std::string& path,
                                     std::size_t width) const {
    const hsize_t rows = h5x::chunk_rows_for(width * sizeof(float), layout.expected_frames);
    return h5x::GrowingDataset(
        parent, name,
        {.path = path, .file_type = H5T_IEEE_F32LE, .row_dims = {width}, .chunk = {rows, width}});
  }

  void create();
  void create_jpeg_datasets(const ActFrame& frame);
  void write(const ActFrame& frame);
};

void ActEpisodeWriter::Impl::create() {
  fid = h5x::create_file(file);
  const hid_t root = fid.get();
  h5x::write_bool(root, "sim", layout.sim);
  if (jpeg()) h5x::write_bool(root, "compress", true);
  h5::Id observations = h5x::create_group(root, "observations");
  qpos = vector_dataset(observations.get(), "qpos", "/observations/qpos", layout.qpos_width);
  qvel = vector_dataset(observations.get(), "qvel", "/observations/qvel", layout.qpos_width);
  if (layout.with_effort) {
    effort =
        vector_dataset(observations.get(), "effort", "/observations/effort", layout.qpos_width);
  }
  images_group = h5x::create_group(observations.get(), "images");
  if (!jpeg()) {
    for (const auto& camera : layout.cameras) {
      const hsize_t h = camera.height_px;
      const hsize_t w = camera.width_px;
      // One image per chunk, as ALOHA writes it: a random-t read touches one chunk.
      images.emplace_back(images_group.get(), camera.name,
                          h5x::GrowingDataset::Spec{.path = "/observations/images/" + camera.name,
                                                    .file_type = H5T_STD_U8LE,
                                                    .row_dims = {h, w, kImageChannels},
                                                    .chunk = {1, h, w, kImageChannels}});
    }
  }
  action = vector_dataset(root, "action", "/action", layout.action_width);
  if (jpeg() && !layout.cameras.empty()) {
    const hsize_t cameras = layout.cameras.size();
    const hsize_t columns = h5x::chunk_rows_for(cameras * sizeof(float), layout.expected_frames);
    // (n_cam, T): time is the second dimension here, so both dimensions may grow.
    compress_len = h5x::GrowingDataset(root, "compress_len",
                                       {.path = "/compress_len",
                                        .file_type = H5T_IEEE_F32LE,
                                        .row_dims = {0},
                                        .chunk = {cameras, columns},
                                        .grow_row_dims = true});
    compress_len.set_dims({cameras, 0});
    jpeg_lengths.resize(layout.cameras.size());
  }
  h5::close_checked(observations, "close group '/observations'");
}

void ActEpisodeWriter::Impl::create_jpeg_datasets(const ActFrame& frame) {
  for (std::size_t c = 0; c < layout.cameras.size(); ++c) {
    const std::size_t first = frame.images[c].size();
    const hsize_t chunk_bytes =
        (first * 2 + kJpegChunkAlignBytes - 1) / kJpegChunkAlignBytes * kJpegChunkAlignBytes;
    const auto& name = layout.cameras[c].name;
    images.emplace_back(images_group.get(), name,
                        h5x::GrowingDataset::Spec{.path = "/observations/images/" + name,
                                                  .file_type = H5T_STD_U8LE,
                                                  .row_dims = {0},
                                                  .chunk = {1, chunk_bytes},
                                                  .grow_row_dims = true,
                                                  .deflate_level = kJpegPaddingDeflateLevel,
                                                  .zero_fill = true});
  }
}

void ActEpisodeWriter::Impl::write(const ActFrame& frame) {
  if (jpeg() && images.empty()) create_jpeg_datasets(frame);
  qpos.append_row(H5T_NATIVE_DOUBLE, frame.qpos.data());
  qvel.append_row(H5T_NATIVE_DOUBLE, frame.qvel.empty() ? zeros.data() : frame.qvel.data());
  if (layout.with_effort) effort.append_row(H5T_NATIVE_DOUBLE, frame.effort.data());
  action.append_row(H5T_NATIVE_DOUBLE, frame.action.data());
  for (std::size_t c = 0; c < images.size(); ++c) {
    const auto& image = frame.images[c];
    if (!jpeg()) {
      images[c].append_row(H5T_NATIVE_UINT8, image.data());
      continue;
    }
    // Rows are padded to the longest JPEG so far; rows written before the
    // width grew read their new tail as the fill value, 0.
    const hsize_t row = frames;
    const hsize_t width = std::max<hsize_t>(images[c].dims()[1], image.size());
    images[c].set_dims({row + 1, width});
    images[c].write_block(H5T_NATIVE_UINT8, {row, 0}, {1, image.size()}, image.data());
    jpeg_lengths[c] = static_cast<float>(image.size());
  }
  if (jpeg() && !layout.cameras.empty()) {
    const hsize_t cameras = layout.cameras.size();
    compress_len.set_dims({cameras, frames + 1});
    compress_len.write_block(H5T_NATIVE_FLOAT, {0, frames}, {cameras, 1}, jpeg_lengths.data());
  }
  ++frames;
}

std::filesystem::path ActEpisodeWriter::episode_path(const std::filesystem::path& folder,
                                                     std::size_t index) {
  return folder / ("episode_" + std::to_string(index) + ".hdf5");
}

ActEpisodeWriter::ActEpisodeWriter(std::filesystem::path file, ActEpisodeLayout layout)
    : impl_(std::make_unique<Impl>()) {
  validate_layout(layout);
  impl_->layout = std::move(layout);
  impl_->zeros.assign(impl_->layout.qpos_width, 0.0);
  impl_->create_guarded(std::move(file), [&] { impl_->create(); });
}

ActEpisodeWriter::~ActEpisodeWriter() {
  if (impl_) impl_->discard_unless_closed();
}

ActEpisodeWriter::ActEpisodeWriter(ActEpisodeWriter&&) noexcept = default;
ActEpisodeWriter& ActEpisodeWriter::operator=(ActEpisodeWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->discard_unless_closed();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

const std::filesystem::path& ActEpisodeWriter::file() const {
  return impl_->file;
}
const ActEpisodeLayout& ActEpisodeWriter::layout() const {
  return impl_->layout;
}
std::size_t ActEpisodeWriter::frames() const {
  return impl_->frames;
}
bool ActEpisodeWriter::is_closed() const {
  return impl_->closed;
}

void ActEpisodeWriter::append(const ActFrame& frame) {
  impl_->require_usable();
  const ActEpisodeLayout& layout = impl_->layout;
  const std::string where = impl_->file_text + ": frame " + std::to_string(impl_->frames) + ": ";
  try {
    check_width("qpos", frame.qpos.size(), layout.qpos_width);
    if (!frame.qvel.empty()) check_width("qvel", frame.qvel.size(), layout.qpos_width);
    if (layout.with_effort || !frame.effort.empty()) {
      check_width("effort", frame.effort.size(), layout.with_effort ? layout.qpos_width : 0);
    }
    check_width("action", frame.action.size(), layout.action_width);
  } catch (const ConfigError& e) {
    throw ConfigError(where + e.what());
  }
  if (frame.images.size() != layout.cameras.size()) {
    throw ConfigError(where + std::to_string(frame.images.size()) + " images for " +
                      std::to_string(layout.cameras.size()) + " cameras");
  }
  for (std::size_t c = 0; c < layout.cameras.size(); ++c) {
    const auto& camera = layout.cameras[c];
    const std::size_t bytes = frame.images[c].size();
    if (impl_->jpeg()) {
      if (bytes == 0 || bytes > kMaxJpegBytes) {
        throw ConfigError(where + "camera '" + camera.name + "' JPEG has " + std::to_string(bytes) +
                          " bytes (1 to 16 MiB)");
      }
    } else if (bytes != camera.height_px * camera.width_px * kImageChannels) {
      throw ConfigError(where + "camera '" + camera.name + "' image has " + std::to_string(bytes) +
                        " bytes, " + std::to_string(camera.height_px) + "x" +
                        std::to_string(camera.width_px) + "x3 needs " +
                        std::to_string(camera.height_px * camera.width_px * kImageChannels));
    }
  }
  impl_->guarded([&] { impl_->write(frame); });
}

void ActEpisodeWriter::close() {
  impl_->require_usable();
  if (impl_->frames == 0) {
    throw ConfigError(impl_->file_text + ": an ACT episode needs at least one frame");
  }
  impl_->guarded([&] {
    for (auto* d :
         {&impl_->qpos, &impl_->qvel, &impl_->effort, &impl_->action, &impl_->compress_len}) {
      if (d->get() >= 0) d->close("close dataset");
    }
    for (auto& d : impl_->images) d.close("close dataset");
    h5::close_checked(impl_->images_group, "close group '/observations/images'");
    h5::close_checked(impl_->fid, "close the file");
  });
  impl_->closed = true;
}

}  // namespace seedumi
