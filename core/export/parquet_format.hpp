#pragma once
// Private to core/export/parquet_*.cpp: the Parquet format pieces the writer
// (parquet_writer.cpp: buffering, row groups, the file) is built from. The
// column layout and per-chunk metadata it keeps, the data page encoding and
// chunk statistics (parquet_pages.cpp), and the footer's FileMetaData
// (parquet_footer.cpp). No file I/O here: every function returns bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/export/parquet_writer.hpp"

namespace seedumi::parquet::detail {

// parquet.thrift enum values.
namespace pq {
enum PhysicalType : std::int32_t {
  BOOLEAN = 0,
  INT32 = 1,
  INT64 = 2,
  FLOAT = 4,
  DOUBLE = 5,
  BYTE_ARRAY = 6
};
enum Repetition : std::int32_t { REQUIRED = 0, OPTIONAL = 1, REPEATED = 2 };
enum ConvertedType : std::int32_t { UTF8 = 0, LIST = 3 };
enum Encoding : std::int32_t { PLAIN = 0, RLE = 3 };
enum PageType : std::int32_t { DATA_PAGE = 0 };
enum Codec : std::int32_t { UNCOMPRESSED = 0 };
}  // namespace pq

// The leaf values of one column chunk: scalars one per row, lists flattened.
using LeafValues =
    std::variant<std::vector<std::int32_t>, std::vector<std::int64_t>, std::vector<float>,
                 std::vector<double>, std::vector<bool>, std::vector<std::string>>;

// Index of the ColumnValues / Value alternative each ColumnType takes (same order in both).
inline std::size_t alternative_of(ColumnType type) {
  return static_cast<std::size_t>(type);
}

inline constexpr const char* kAlternativeNames[] = {
    "int32",  "int64",         "float32",       "float64",     "bool",
    "string", "list<float32>", "list<float64>", "list<int64>", "list<string>"};

LeafValues empty_leaf(ColumnType type);
pq::PhysicalType physical_type(ColumnType type);

template <typename T>
void append_raw(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Bytes a value takes in a PLAIN page (bools counted as a byte: close enough
// for sizing row groups and pages).
template <typename T>
std::size_t plain_bytes(const T& value) {
  if constexpr (std::is_same_v<T, std::string>) {
    return 4 + value.size();
  } else {
    return sizeof(T);
  }
}

// A list's PLAIN bytes plus its 4-byte length (as buffered, for sizing).
template <typename T>
std::size_t list_bytes(const std::vector<T>& list) {
  std::size_t bytes = 4;
  for (const auto& v : list) bytes += plain_bytes(v);
  return bytes;
}

struct Statistics {
  std::optional<std::string> min_value;  // PLAIN encoding of the value, strings without length
  std::optional<std::string> max_value;
  std::int64_t null_count = 0;
};

struct ChunkMeta {
  std::int64_t num_values = 0;  // levels, i.e. values plus empty lists
  std::int64_t data_page_offset = 0;
  std::int64_t total_bytes = 0;
  bool has_levels = false;
  Statistics stats;
};

struct RowGroupMeta {
  std::vector<ChunkMeta> columns;
  std::int64_t num_rows = 0;
  std::int64_t file_offset = 0;
  std::int64_t total_bytes = 0;
};

// One schema column and its buffered rows.
struct Column {
  ColumnSpec spec;
  LeafValues values;
  std::vector<std::uint32_t> list_sizes;  // lists: elements per buffered row
  unsigned max_definition = 0;
  unsigned max_repetition = 0;
  unsigned empty_list_definition = 0;  // definition level of a present, empty list
};

// A column with its levels for `spec`, and no rows.
Column make_column(const ColumnSpec& spec);

// ---------------------------------------------------------------- pages (parquet_pages.cpp)

// Rows [first_row, end_row) holding leaf values [first_value, end_value).
struct PageRange {
  std::size_t first_row = 0;
  std::size_t end_row = 0;
  std::size_t first_value = 0;
  std::size_t end_value = 0;
};

// Splits the column's `rows` buffered rows into pages. Pages end at row
// boundaries (readers expect a list to stay in one page) once their values
// reach `page_bytes`.
std::vector<PageRange> page_ranges(const Column& column, std::size_t rows, std::size_t page_bytes);

// A data page v1 body: repetition and definition levels (RLE / bit-packed
// hybrid), then the PLAIN values. `levels` is set to the page's level count.
std::string encode_page_body(const Column& column, const PageRange& page, std::size_t& levels);

// The PageHeader of an uncompressed data page v1 (the caller checked that both
// sizes fit an int32).
std::string encode_page_header(std::size_t body_bytes, std::size_t levels);

// min/max of the chunk's values; null_count is left to the caller.
Statistics leaf_statistics(const LeafValues& values);

std::size_t leaf_count(const LeafValues& values);

// ---------------------------------------------------------------- footer (parquet_footer.cpp)

// FileMetaData: the schema, every row group's column chunks, the key/value
// metadata and the column orders.
std::string encode_footer(
    const std::vector<Column>& columns, const std::vector<RowGroupMeta>& row_groups,
    std::int64_t num_rows,
    const std::vector<std::pair<std::string, std::string>>& key_value_metadata);

}  // namespace seedumi::parquet::detail
