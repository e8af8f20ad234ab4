#pragma once
// Streams a Diffusion Policy / UMI "ReplayBuffer" dataset in zarr v2:
//   .zgroup, data/.zgroup, data/<key>/{.zarray, chunks}, meta/.zgroup,
//   meta/episode_ends/{.zarray, 0}
// Every data/<key> array has the total step count as its first dimension and
// is chunked along it only; meta/episode_ends holds the cumulative int64 end
// index of each episode, uncompressed (what ReplayBuffer.copy_from_path and
// zarr.open expect).
//
// Memory stays bounded by one chunk per array: rows are buffered until their
// chunk is full, then compressed and written. The trailing partial chunk is
// written padded with the fill value (0) at close(); appending to an existing
// dataset reads that chunk back and rewrites it once it grows.
//
// Not thread-safe: one thread drives one writer.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace seedumi {

enum class ZarrStoreKind {
  Directory = 0,  // a folder (".zarr"): the only kind that can be appended to later
  Zip,            // one ".zarr.zip" file, entries STORED (chunks are compressed already)
};

enum class ZarrOpenMode {
  Create = 0,  // the root must not exist yet
  Append,      // Directory only: continue an existing dataset (created if missing)
};

enum class ZarrDtype { UInt8 = 0, Int32, Int64, Float32, Float64 };

// A codec numcodecs decodes without extra packages (Debian's python3-numcodecs).
struct ZarrCompressor {
  enum class Kind { None = 0, Zstd };
  Kind kind = Kind::None;
  int level = 0;  // zstd level, 1..22
  static ZarrCompressor none() { return {}; }
  static ZarrCompressor zstd(int level) { return {Kind::Zstd, level}; }
  bool operator==(const ZarrCompressor&) const = default;
};

struct ZarrArraySpec {
  std::string key;  // stored as data/<key>
  ZarrDtype dtype = ZarrDtype::Float32;
  std::vector<std::uint64_t>
      row_shape;                     // shape of one step, e.g. {26} or {224, 224, 3}; {} = scalar
  std::uint64_t rows_per_chunk = 1;  // chunk length along the step dimension
  ZarrCompressor compressor;
};

struct ZarrWriterOptions {
  ZarrOpenMode mode = ZarrOpenMode::Create;
};

class ZarrReplayBufferWriter {
 public:
  // Create: ConfigError if `root_path` exists. Append (Directory only): reads the
  // existing metadata and episode_ends; FormatError if they are not a
  // ReplayBuffer this writer can continue. IoError for any file failure.
  ZarrReplayBufferWriter(std::filesystem::path root_path, ZarrStoreKind kind,
                         ZarrWriterOptions options = {});
  // Without close(), the destructor abandons the export: a Zip's "<root>.tmp" and
  // a created folder are removed; an appended folder keeps its old metadata, so
  // readers still see exactly the dataset as it was before (new chunks lie beyond
  // its shape and the next append overwrites them).
  ~ZarrReplayBufferWriter();
  ZarrReplayBufferWriter(const ZarrReplayBufferWriter&) = delete;
  ZarrReplayBufferWriter& operator=(const ZarrReplayBufferWriter&) = delete;
  ZarrReplayBufferWriter(ZarrReplayBufferWriter&&) noexcept;
  ZarrReplayBufferWriter& operator=(ZarrReplayBufferWriter&&) noexcept;

  // Declares data/<key>. In Append mode an existing key must match dtype, row
  // shape, chunks and compressor exactly (ConfigError naming the key), and a new
  // key is refused once the dataset holds steps (it would lack their rows).
  void define_array(const ZarrArraySpec& spec);

  // Appends whole rows to data/<key>, row-major; the element type must be the
  // array's dtype and the count a multiple of the row size (ConfigError otherwise).
  void append_rows(std::string_view key, std::span<const std::uint8_t> values);
  void append_rows(std::string_view key, std::span<const std::int32_t> values);
  void append_rows(std::string_view key, std::span<const std::int64_t> values);
  void append_rows(std::string_view key, std::span<const float> values);
  void append_rows(std::string_view key, std::span<const double> values);

  // Closes the episode: every array must have received the same, non-zero
  // number of rows since the previous end (ConfigError naming a key that differs).
  void end_episode();

  // Writes the trailing chunks and all metadata, makes it durable (syncfs) and,
  // for Zip, writes the central directory and renames "<root>.tmp" to the root.
  // Rows of an episode that was never ended are dropped (not in any shape).
  void close();
  bool is_closed() const;

  const std::filesystem::path& root_path() const;
  std::uint64_t total_steps() const;    // sum of ended episodes' lengths
  std::uint64_t episode_count() const;  // ended episodes, including pre-existing ones

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The zarr v2 typestr of a dtype: "|u1", "<i4", "<i8", "<f4", "<f8".
std::string_view zarr_dtype_string(ZarrDtype dtype);

}  // namespace seedumi
