#pragma once
// A small streaming Parquet writer for dataset export (LeRobot v3.0 data/ and
// meta/ tables). Debian 12 packages no Arrow, and export needs only a few
// column types, so the format is written here directly (parquet.thrift):
// PLAIN values, data pages v1, RLE/bit-packed levels, no compression, column
// chunk statistics in min_value/max_value, and the schema pyarrow writes for
// the same Arrow types, so pyarrow / HF datasets read back the types LeRobot
// expects (int64, float32, string, list<float32>, list<string>, ...).
//
// Every column chunk carries min_value/max_value (NaN left out, strings by
// unsigned bytes and stored whole) and null_count, which, as in Arrow and
// DuckDB, counts a list column's empty lists.
//
// Memory is bounded by one row group: rows are buffered per column and the row
// group is written when it reaches options.row_group_rows or row_group_bytes.
//
// The file is written in place at `path`. Until close() returns it has no
// footer, so every Parquet reader rejects it (a crash or an exception leaves no
// file that looks valid); callers that publish files write to a staging path
// and rename after close().
//
// Not thread-safe: one writer per thread. No null values: every appended value
// is present (the columns may still be declared OPTIONAL, as pyarrow does).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace seedumi::parquet {

enum class ColumnType {
  Int32 = 0,    // INT32
  Int64,        // INT64
  Float32,      // FLOAT
  Float64,      // DOUBLE
  Bool,         // BOOLEAN
  String,       // BYTE_ARRAY, STRING logical type (UTF8): the caller passes valid UTF-8
  ListFloat32,  // LIST of FLOAT, the standard 3-level list
  ListFloat64,  // LIST of DOUBLE
  ListInt64,    // LIST of INT64
  ListString,   // LIST of BYTE_ARRAY STRING (Arrow list<string>, LeRobot's episodes "tasks")
};
const char* column_type_name(ColumnType type);
bool is_list(ColumnType type);

struct ColumnSpec {
  std::string name;
  ColumnType type = ColumnType::Int64;
  // false (pyarrow's default for nullable Arrow fields): the column (for a
  // list: the outer group and the element) is OPTIONAL, with definition levels
  // that say every value is present. true: REQUIRED, no levels; a list's outer
  // group and element become REQUIRED too.
  bool required = false;
};

struct ParquetWriterOptions {
  std::size_t row_group_rows = 10000;
  // Also end a row group once its buffered values reach this size, so wide
  // lists or long strings cannot grow memory without bound.
  std::size_t row_group_bytes = 64u << 20;
  // Target size of one data page's values; pages end at row boundaries.
  std::size_t page_bytes = 1u << 20;
  // Footer key/value metadata, in order (e.g. "huggingface" -> features JSON).
  std::vector<std::pair<std::string, std::string>> key_value_metadata;
  // fdatasync before close() returns, so a following rename publishes data
  // that is on disk.
  bool sync_on_close = true;
};

// One column's values for a batch of rows. Scalars: one element per row.
// Lists: one vector per row (may be empty).
using ColumnValues =
    std::variant<std::vector<std::int32_t>, std::vector<std::int64_t>, std::vector<float>,
                 std::vector<double>, std::vector<bool>, std::vector<std::string>,
                 std::vector<std::vector<float>>, std::vector<std::vector<double>>,
                 std::vector<std::vector<std::int64_t>>, std::vector<std::vector<std::string>>>;

// One value of one row, for append_row(). The alternative must match the
// column's type exactly (an int literal is int32_t: write INT64 values as
// std::int64_t{5}).
using Value =
    std::variant<std::int32_t, std::int64_t, float, double, bool, std::string, std::vector<float>,
                 std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>>;

class ParquetWriter {
 public:
  // Creates (truncates) `path` and writes the leading magic. ConfigError for an
  // invalid schema or options (empty or duplicate names, no columns, zero
  // limits), IoError when the file cannot be created.
  ParquetWriter(std::filesystem::path path, std::vector<ColumnSpec> schema,
                ParquetWriterOptions options = {});
  // Without close(): closes the descriptor and leaves the footerless file.
  ~ParquetWriter();
  ParquetWriter(const ParquetWriter&) = delete;
  ParquetWriter& operator=(const ParquetWriter&) = delete;
  ParquetWriter(ParquetWriter&&) noexcept;
  ParquetWriter& operator=(ParquetWriter&&) noexcept;

  const std::filesystem::path& path() const;
  const std::vector<ColumnSpec>& schema() const;
  std::int64_t rows() const;               // appended so far
  std::size_t row_groups_written() const;  // flushed to the file so far

  // Appends a batch: one entry per schema column, in schema order, all with the
  // same number of rows. The batch is checked whole first (ConfigError naming
  // the file and column for a wrong type or length), so a rejected batch
  // appends nothing. May write one or more row groups (IoError on failure).
  void append_columns(const std::vector<ColumnValues>& columns);
  // Appends one row: one value per schema column, in schema order.
  void append_row(const std::vector<Value>& row);

  // Writes the buffered rows as a row group now (nothing when none are buffered).
  void flush_row_group();

  // Writes the last row group and the footer, syncs (options.sync_on_close)
  // and closes the file. The writer accepts no further calls afterwards. After
  // any IoError the writer is failed: later calls throw IoError too.
  void close();
  bool is_closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi::parquet
