#pragma once
// A stream on disk is a table: named columns, each of fixed width, one row per
// sample. Every schema starts with t_device_ns and t_host_ns. The HDF5 writer
// and reader are generic over schemas; samples convert to rows here.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/samples/samples.hpp"

namespace seedumi {

inline constexpr std::size_t kEventTextBytes = 128;

enum class ColumnType : std::uint8_t { Int64 = 0, Int32, UInt32, Float64, Text };
std::size_t element_size(ColumnType type);  // Text: kEventTextBytes
std::string_view column_type_name(ColumnType type);

struct ColumnSpec {
  std::string name;
  ColumnType type = ColumnType::Float64;
  std::size_t width = 1;  // values per row (20 for a joint vector)
  std::string unit;       // "ns", "rad", "m", "N.m", "" ...
  std::size_t row_bytes() const { return element_size(type) * width; }
};

struct StreamSchema {
  std::string name;
  std::vector<ColumnSpec> columns;
  double nominal_rate_hz = 0.0;
  std::size_t chunk_rows = 1024;                            // HDF5 chunk length along time
  std::size_t column_index(std::string_view column) const;  // throws ConfigError if absent
};

StreamSchema schema_for(StreamKind kind);

// Rows accumulated column by column; handed to the episode writer in one go.
class ColumnBatch {
 public:
  explicit ColumnBatch(const StreamSchema& schema);
  std::size_t rows() const { return rows_; }
  std::size_t column_count() const { return columns_.size(); }
  const std::vector<std::byte>& column(std::size_t index) const { return columns_[index]; }
  void clear();

  // Low-level appends; a row is complete once every column got one value set.
  void put(std::size_t column, const void* data, std::size_t bytes);
  void end_row() { ++rows_; }

 private:
  std::vector<std::vector<std::byte>> columns_;
  std::size_t rows_ = 0;
};

void append_row(ColumnBatch& batch, const EncoderSample& sample);
void append_row(ColumnBatch& batch, const JointCommandSample& sample);
void append_row(ColumnBatch& batch, const JointStateSample& sample);
void append_row(ColumnBatch& batch, const PoseSample& sample);
// Fisheye rows carry the frame's timestamps and its presentation time in the video file.
void append_row(ColumnBatch& batch, const FrameSample& sample, std::int64_t video_pts_us);
void append_row(ColumnBatch& batch, const EventSample& sample);

}  // namespace seedumi
