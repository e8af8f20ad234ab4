#pragma once
// Reads episode files written by EpisodeFileWriter: closed ones, ones still
// being written (SWMR), and ones whose writer died. Every problem with the
// file surfaces as FormatError (content) or IoError (missing, permissions),
// with a message that starts with the file path; never as a crash.
//
// Not thread-safe: use one reader per thread (readers of the same file in
// different threads are fine; HDF5 serialises them internally).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/episode/episode_header.hpp"
#include "core/samples/samples.hpp"
#include "core/samples/stream_schema.hpp"

namespace seedumi {

enum class ReadMode : std::uint8_t {
  Closed = 0,  // a finished file
  Swmr,        // a file a writer is still writing, or whose writer died
  // A file whose writer died outside SWMR mode (during creation or while
  // writing the footer): ignores the "open for write" flags without changing
  // the file. For recovery; the content may be incomplete.
  Salvage,
};

enum class TimeBase : std::uint8_t { Host = 0, Device };

struct StreamInfo {
  StreamSchema schema;  // rebuilt from the file
  std::size_t rows = 0;
  // 0 (host) and kNoDeviceTime (device) when the stream has no rows.
  TimeNs first_t_host_ns = 0;
  TimeNs last_t_host_ns = 0;
  TimeNs first_t_device_ns = kNoDeviceTime;
  TimeNs last_t_device_ns = kNoDeviceTime;
  double measured_rate_hz = 0.0;           // (rows - 1) / host time span; 0 below 2 rows
  std::optional<StreamCounters> counters;  // from the footer, when written
  // Swmr and Salvage modes only: why the first or last row's times could not
  // be read (a torn or corrupt chunk); the times above are then left unset.
  // In Closed mode such a file fails to open instead.
  std::string problem;
};

// Half-open row interval [begin, end).
struct RowRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
  bool operator==(const RowRange&) const = default;
};

// One row of the fisheye stream: the pixels are in the video file.
struct FrameRow {
  Timestamp t;
  std::int64_t frame_index = 0;
  std::int64_t video_pts_us = 0;
};

class EpisodeReader {
 public:
  // IoError: the file is missing or cannot be read (permissions, a folder).
  // FormatError: anything else that makes it unreadable as an episode.
  // A file this process already has open (another reader, or a writer) shares
  // HDF5's state for it: open each file once per process.
  static EpisodeReader open(const std::filesystem::path& file, ReadMode mode = ReadMode::Closed);
  ~EpisodeReader();
  EpisodeReader(EpisodeReader&&) noexcept;
  EpisodeReader& operator=(EpisodeReader&&) noexcept;
  EpisodeReader(const EpisodeReader&) = delete;
  EpisodeReader& operator=(const EpisodeReader&) = delete;

  const std::filesystem::path& file() const;
  ReadMode mode() const;
  const EpisodeFileHeader& header() const;
  const std::vector<StreamInfo>& streams() const;  // in the writer's order
  bool has_stream(std::string_view stream) const;
  const StreamInfo& stream(std::string_view stream) const;  // FormatError if absent

  // Swmr mode: picks up rows flushed since open or the last refresh (the
  // header and footer are read at open only). Other modes: does nothing.
  void refresh();

  // Rows [row_begin, row_end) of one column, flattened row-major (rows * width
  // values). FormatError if the stream or column is absent or of another type;
  // ConfigError if the range exceeds the stream's rows.
  std::vector<std::int64_t> read_int64(std::string_view stream, std::string_view column,
                                       std::size_t row_begin, std::size_t row_end) const;
  std::vector<std::int32_t> read_int32(std::string_view stream, std::string_view column,
                                       std::size_t row_begin, std::size_t row_end) const;
  std::vector<std::uint32_t> read_uint32(std::string_view stream, std::string_view column,
                                         std::size_t row_begin, std::size_t row_end) const;
  std::vector<double> read_float64(std::string_view stream, std::string_view column,
                                   std::size_t row_begin, std::size_t row_end) const;
  // A float64 column narrowed to float by HDF5 while it reads (round to
  // nearest, as static_cast<float>): half the memory, no double copy. For
  // views; FormatError for a column of another type.
  std::vector<float> read_float64_as_float(std::string_view stream, std::string_view column,
                                           std::size_t row_begin, std::size_t row_end) const;
  std::vector<std::string> read_text(std::string_view stream, std::string_view column,
                                     std::size_t row_begin, std::size_t row_end) const;
  // The column's elements exactly as stored (element_size(type) * width bytes a row).
  std::vector<std::byte> read_bytes(std::string_view stream, std::string_view column,
                                    std::size_t row_begin, std::size_t row_end) const;

  // Typed rows of the standard streams (schema_for); `stream` names the
  // stream in this file, e.g. "human_encoders".
  std::vector<EncoderSample> read_encoders(std::string_view stream, std::size_t row_begin,
                                           std::size_t row_end) const;
  std::vector<JointCommandSample> read_commands(std::string_view stream, std::size_t row_begin,
                                                std::size_t row_end) const;
  std::vector<JointStateSample> read_joint_state(std::string_view stream, std::size_t row_begin,
                                                 std::size_t row_end) const;
  std::vector<PoseSample> read_poses(std::string_view stream, std::size_t row_begin,
                                     std::size_t row_end) const;
  std::vector<EventSample> read_events(std::string_view stream, std::size_t row_begin,
                                       std::size_t row_end) const;
  std::vector<FrameRow> read_frames(std::string_view stream, std::size_t row_begin,
                                    std::size_t row_end) const;

  // Time columns must be non-decreasing (host times always are). Both use a
  // binary search that reads O(log rows) single values.
  // The last row whose time is <= t; nullopt if every row is later (or none).
  std::optional<std::size_t> row_at_or_before(std::string_view stream, TimeNs t,
                                              TimeBase base) const;
  // Rows whose time lies in [t0, t1).
  RowRange rows_in_range(std::string_view stream, TimeNs t0, TimeNs t1, TimeBase base) const;

 private:
  struct Impl;
  explicit EpisodeReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
