#pragma once
// Writes one episode in the ACT / ALOHA HDF5 layout (tonyzhaozh/act and
// MarkFzp/act-plus-plus read it; one file per episode, episode_{i}.hdf5):
//
//   attrs:  sim (numpy bool), compress (numpy bool, JPEG storage only)
//   /observations/qpos    (T, D) float32
//   /observations/qvel    (T, D) float32   (ACT reads it even though it does not train on it)
//   /observations/effort  (T, D) float32   (optional)
//   /observations/images/{cam}  (T, H, W, 3) uint8, chunks (1, H, W, 3)
//                         JPEG storage: (T, max_len) uint8, each row one JPEG, zero padded
//   /action               (T, A) float32
//   /compress_len         (n_cam, T) float32, JPEG storage only: bytes of each JPEG,
//                         rows in the layout's camera order (as ALOHA's recorder writes it)
//
// float32 because that is what ALOHA's own recorders store (h5py's default
// dtype), and plain ACT builds its normalisation statistics in the stored dtype.
// Streaming: every dataset grows one row per append(), so memory does not grow
// with the episode. Plain ACT needs every episode of a dataset to have the same
// length (it torch.stack's them) and at least two episodes; act-plus-plus does not.
//
// Not thread-safe; different writers (files) may run on different threads.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace seedumi {

struct ActCamera {
  std::string name;  // "cam_high", "cam_left_wrist": the loader's camera_names
  std::size_t height_px = 0;
  std::size_t width_px = 0;
};

enum class ActImageStorage : std::uint8_t {
  Raw = 0,  // (T, H, W, 3) RGB bytes, both ACT and act-plus-plus read it
  Jpeg,     // act-plus-plus only: the caller hands in encoded JPEG bytes per frame
};

struct ActEpisodeLayout {
  std::size_t qpos_width = 0;    // D: qpos, qvel and effort are D wide
  std::size_t action_width = 0;  // A
  bool with_effort = false;
  std::vector<ActCamera> cameras;
  ActImageStorage image_storage = ActImageStorage::Raw;
  // ACT takes actions from t (sim) or from t-1 (real) for the observation at t.
  bool sim = false;
  // Frames the caller expects (0: unknown). Only sizes chunks; any number of
  // frames may be appended.
  std::size_t expected_frames = 0;
};

// One time step. Spans must stay valid for the duration of append().
struct ActFrame {
  std::span<const double> qpos;    // qpos_width values (rad, m: the robot's joint units)
  std::span<const double> qvel;    // qpos_width values, or empty: stored as zeros
  std::span<const double> effort;  // qpos_width values when with_effort
  std::span<const double> action;  // action_width values
  // One per camera, in layout order: Raw, height_px * width_px * 3 RGB bytes
  // (row-major, channel last); Jpeg, one complete JPEG file's bytes.
  std::vector<std::span<const std::uint8_t>> images;
};

class ActEpisodeWriter {
 public:
  // `folder` / "episode_{index}.hdf5": the name the ACT loaders look for.
  static std::filesystem::path episode_path(const std::filesystem::path& folder, std::size_t index);

  // Creates `file` (never overwrites: IoError if it exists) with every group and
  // dataset. Throws ConfigError for an invalid layout, IoError for file failures.
  ActEpisodeWriter(std::filesystem::path file, ActEpisodeLayout layout);
  // Without a successful close() the file is deleted: an unfinished episode
  // would train as a valid, shorter one.
  ~ActEpisodeWriter();
  ActEpisodeWriter(const ActEpisodeWriter&) = delete;
  ActEpisodeWriter& operator=(const ActEpisodeWriter&) = delete;
  ActEpisodeWriter(ActEpisodeWriter&&) noexcept;
  ActEpisodeWriter& operator=(ActEpisodeWriter&&) noexcept;

  const std::filesystem::path& file() const;
  const ActEpisodeLayout& layout() const;
  std::size_t frames() const;  // appended so far

  // Appends one time step to every dataset. ConfigError (nothing written) for
  // a frame that does not fit the layout; IoError for a file failure, after
  // which the writer refuses further calls and the file is deleted.
  void append(const ActFrame& frame);

  // Closes the file; ConfigError if no frame was appended (the loaders need at
  // least one). The writer accepts no further calls afterwards.
  void close();
  bool is_closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
