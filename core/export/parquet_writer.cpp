#include "core/export/parquet_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <type_traits>

#include "core/errors.hpp"
#include "core/export/thrift_compact.hpp"

namespace seedumi::parquet {

// Values are copied to the file as they lie in memory (PLAIN is little-endian).
static_assert(std::endian::native == std::endian::little,
              "the Parquet writer assumes little-endian");

namespace {

using thrift::CompactWriter;
using TType = CompactWriter::Type;

constexpr char kMagic[] = "PAR1";
constexpr std::size_t kMagicBytes = 4;
constexpr const char* kCreatedBy = "seedumi parquet writer";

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
std::size_t alternative_of(ColumnType type) {
  return static_cast<std::size_t>(type);
}

constexpr const char* kAlternativeNames[] = {
    "int32",  "int64",         "float32",       "float64",     "bool",
    "string", "list<float32>", "list<float64>", "list<int64>", "list<string>"};

LeafValues empty_leaf(ColumnType type) {
  switch (type) {
    case ColumnType::Int32:
      return std::vector<std::int32_t>{};
    case ColumnType::Int64:
    case ColumnType::ListInt64:
      return std::vector<std::int64_t>{};
    case ColumnType::Float32:
    case ColumnType::ListFloat32:
      return std::vector<float>{};
    case ColumnType::Float64:
    case ColumnType::ListFloat64:
      return std::vector<double>{};
    case ColumnType::Bool:
      return std::vector<bool>{};
    case ColumnType::String:
    case ColumnType::ListString:
      return std::vector<std::string>{};
  }
  return std::vector<std::int64_t>{};
}

pq::PhysicalType physical_type(ColumnType type) {
  switch (type) {
    case ColumnType::Int32:
      return pq::INT32;
    case ColumnType::Int64:
    case ColumnType::ListInt64:
      return pq::INT64;
    case ColumnType::Float32:
    case ColumnType::ListFloat32:
      return pq::FLOAT;
    case ColumnType::Float64:
    case ColumnType::ListFloat64:
      return pq::DOUBLE;
    case ColumnType::Bool:
      return pq::BOOLEAN;
    case ColumnType::String:
    case ColumnType::ListString:
      return pq::BYTE_ARRAY;
  }
  return pq::INT64;
}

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

// Definition and repetition levels as the RLE / bit-packed hybrid (the only
// level encoding data page v1 readers must support for nested columns). Runs
// of 8 or more equal levels become RLE runs; the rest are bit-packed in groups
// of 8, topped up from the next run so that padding occurs only at the end.
void append_levels(const std::vector<std::uint8_t>& levels, unsigned bit_width, std::string& out) {
  std::string body;
  const auto varint = [&body](std::uint64_t v) {
    while (v >= 0x80) {
      body.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    body.push_back(static_cast<char>(v));
  };
  std::vector<std::uint8_t> literals;
  const auto flush_literals = [&] {
    if (literals.empty()) return;
    literals.resize((literals.size() + 7) / 8 * 8, 0);
    varint(((literals.size() / 8) << 1) | 1);
    for (std::size_t group = 0; group < literals.size(); group += 8) {
      std::uint64_t bits = 0;  // 8 values of at most 8 bits each
      for (std::size_t j = 0; j < 8; ++j)
        bits |= std::uint64_t{literals[group + j]} << (j * bit_width);
      for (unsigned b = 0; b < bit_width; ++b)
        body.push_back(static_cast<char>((bits >> (8 * b)) & 0xff));
    }
    literals.clear();
  };
  std::size_t i = 0;
  while (i < levels.size()) {
    std::size_t run = 1;
    while (i + run < levels.size() && levels[i + run] == levels[i]) ++run;
    const std::size_t top_up = (8 - literals.size() % 8) % 8;
    if (run >= top_up + 8) {
      literals.insert(literals.end(), top_up, levels[i]);
      i += top_up;
      run -= top_up;
      flush_literals();
      varint(run << 1);
      body.push_back(static_cast<char>(levels[i]));  // bit widths here are <= 8: one byte
      i += run;
    } else {
      literals.insert(literals.end(), run, levels[i]);
      i += run;
    }
  }
  flush_literals();
  append_raw(out, static_cast<std::uint32_t>(body.size()));  // v1 pages prefix the length
  out += body;
}

unsigned bit_width_of(unsigned max_level) {
  return max_level == 0 ? 0 : static_cast<unsigned>(std::bit_width(max_level));
}

template <typename T>
void append_plain(const std::vector<T>& values, std::size_t begin, std::size_t end,
                  std::string& out) {
  if constexpr (std::is_same_v<T, bool>) {
    unsigned char byte = 0;
    for (std::size_t i = begin; i < end; ++i) {
      if (values[i]) byte = static_cast<unsigned char>(byte | (1u << ((i - begin) % 8)));
      if ((i - begin) % 8 == 7) {
        out.push_back(static_cast<char>(byte));
        byte = 0;
      }
    }
    if ((end - begin) % 8 != 0) out.push_back(static_cast<char>(byte));
  } else if constexpr (std::is_same_v<T, std::string>) {
    for (std::size_t i = begin; i < end; ++i) {
      append_raw(out, static_cast<std::uint32_t>(values[i].size()));
      out += values[i];
    }
  } else {
    const auto* first = reinterpret_cast<const char*>(values.data() + begin);
    out.append(first, (end - begin) * sizeof(T));
  }
}

struct Statistics {
  std::optional<std::string> min_value;  // PLAIN encoding of the value, strings without length
  std::optional<std::string> max_value;
  std::int64_t null_count = 0;
};

template <typename T>
std::string stat_bytes(const T& value) {
  if constexpr (std::is_same_v<T, std::string>) {
    return value;
  } else if constexpr (std::is_same_v<T, bool>) {
    return std::string(1, value ? '\1' : '\0');
  } else {
    std::string out;
    append_raw(out, value);
    return out;
  }
}

// Min/max in the type's defined order (signed integers, IEEE floats without
// NaN, strings by unsigned bytes). Floats follow the spec: NaN is ignored, a
// zero min is written as -0.0 and a zero max as +0.0 so either zero is covered.
template <typename T>
void fill_min_max(const std::vector<T>& values, Statistics& stats) {
  std::optional<T> lo;
  std::optional<T> hi;
  for (const auto& v : values) {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(v)) continue;
    }
    if (!lo || v < *lo) lo = v;
    if (!hi || *hi < v) hi = v;
  }
  if (!lo) return;
  if constexpr (std::is_floating_point_v<T>) {
    if (*lo == T{0}) lo = -T{0};
    if (*hi == T{0}) hi = T{0};
  }
  stats.min_value = stat_bytes(*lo);
  stats.max_value = stat_bytes(*hi);
}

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

struct Column {
  ColumnSpec spec;
  LeafValues values;
  std::vector<std::uint32_t> list_sizes;  // lists: elements per buffered row
  unsigned max_definition = 0;
  unsigned max_repetition = 0;
  unsigned empty_list_definition = 0;  // definition level of a present, empty list
};

std::string io_message(const std::filesystem::path& path, const std::string& what) {
  return path.string() + ": " + what + ": " + std::strerror(errno);
}

}  // namespace

const char* column_type_name(ColumnType type) {
  return kAlternativeNames[alternative_of(type)];
}

bool is_list(ColumnType type) {
  return type == ColumnType::ListFloat32 || type == ColumnType::ListFloat64 ||
         type == ColumnType::ListInt64 || type == ColumnType::ListString;
}

struct ParquetWriter::Impl {
  std::filesystem::path path;
  std::vector<ColumnSpec> schema;
  ParquetWriterOptions options;
  std::vector<Column> columns;
  int fd = -1;
  bool closed = false;
  bool failed = false;
  std::int64_t file_bytes = 0;  // written so far: the next write's offset
  std::int64_t rows_appended = 0;
  std::size_t buffered_rows = 0;
  std::size_t buffered_bytes = 0;
  std::vector<RowGroupMeta> row_groups;

  std::string where(const Column& column) const {
    return path.string() + ": column '" + column.spec.name + "': ";
  }

  void check_usable() const {
    if (failed) throw IoError(path.string() + ": an earlier write failed; the file is incomplete");
    if (closed) throw ConfigError(path.string() + ": the Parquet writer is already closed");
  }

  void write_all(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        failed = true;
        throw IoError(io_message(path, "write failed"));
      }
      done += static_cast<std::size_t>(n);
    }
    file_bytes += static_cast<std::int64_t>(bytes.size());
  }

  // Buffered bytes of row `row` of a batch (used to end row groups by size).
  std::size_t row_bytes(const std::vector<ColumnValues>& batch, std::size_t row) const {
    std::size_t bytes = 0;
    for (const auto& column : batch) {
      std::visit(
          [&](const auto& values) {
            using Row = typename std::decay_t<decltype(values)>::value_type;
            if constexpr (std::is_same_v<Row, bool>) {
              bytes += 1;
            } else if constexpr (std::is_same_v<Row, std::string>) {
              bytes += plain_bytes(values[row]);
            } else if constexpr (std::is_arithmetic_v<Row>) {
              bytes += sizeof(Row);
            } else {
              bytes += list_bytes(values[row]);
            }
          },
          column);
    }
    return bytes;
  }

  std::size_t value_bytes(const Value& value) const {
    return std::visit(
        [](const auto& v) -> std::size_t {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string> || std::is_arithmetic_v<V>) {
            return plain_bytes(v);
          } else {
            return list_bytes(v);
          }
        },
        value);
  }

  // Copies rows [begin, end) of `source` (already type-checked) into the buffer.
  void buffer_rows(Column& column, const ColumnValues& source, std::size_t begin, std::size_t end) {
    std::visit(
        [&](const auto& rows) {
          using Row = typename std::decay_t<decltype(rows)>::value_type;
          if constexpr (std::is_same_v<Row, bool> || std::is_same_v<Row, std::string> ||
                        std::is_arithmetic_v<Row>) {
            auto& leaf = std::get<std::vector<Row>>(column.values);
            leaf.insert(leaf.end(), rows.begin() + static_cast<std::ptrdiff_t>(begin),
                        rows.begin() + static_cast<std::ptrdiff_t>(end));
          } else {
            auto& leaf = std::get<std::vector<typename Row::value_type>>(column.values);
            for (std::size_t r = begin; r < end; ++r) {
              leaf.insert(leaf.end(), rows[r].begin(), rows[r].end());
              column.list_sizes.push_back(static_cast<std::uint32_t>(rows[r].size()));
            }
          }
        },
        source);
  }

  void buffer_value(Column& column, const Value& value) {
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string> || std::is_arithmetic_v<V>) {
            std::get<std::vector<V>>(column.values).push_back(v);
          } else {
            auto& leaf = std::get<std::vector<typename V::value_type>>(column.values);
            leaf.insert(leaf.end(), v.begin(), v.end());
            column.list_sizes.push_back(static_cast<std::uint32_t>(v.size()));
          }
        },
        value);
  }

  void check_list_size(const Column& column, std::size_t size) const {
    if (size > std::numeric_limits<std::uint32_t>::max() / 16) {
      throw ConfigError(where(column) + "a list of " + std::to_string(size) +
                        " elements is too long for one Parquet page");
    }
  }

  void write_row_group() {
    if (buffered_rows == 0) return;
    RowGroupMeta group;
    group.num_rows = static_cast<std::int64_t>(buffered_rows);
    group.file_offset = file_bytes;
    for (auto& column : columns) {
      group.columns.push_back(write_column_chunk(column));
      group.total_bytes += group.columns.back().total_bytes;
      std::visit([](auto& leaf) { leaf.clear(); }, column.values);  // keeps the capacity
      column.list_sizes.clear();
    }
    row_groups.push_back(std::move(group));
    buffered_rows = 0;
    buffered_bytes = 0;
  }

  ChunkMeta write_column_chunk(const Column& column) {
    ChunkMeta chunk;
    chunk.data_page_offset = file_bytes;
    chunk.has_levels = column.max_definition > 0 || column.max_repetition > 0;
    std::visit(
        [&](const auto& leaf) {
          fill_min_max(leaf, chunk.stats);
          const bool list = is_list(column.spec.type);
          // Pages end at row boundaries (readers expect a list to stay in one
          // page) once their values reach options.page_bytes.
          std::size_t row = 0;
          std::size_t value = 0;
          while (row < buffered_rows) {
            const std::size_t first_row = row;
            const std::size_t first_value = value;
            std::size_t page_value_bytes = 0;
            while (row < buffered_rows && page_value_bytes < options.page_bytes) {
              const std::size_t n = list ? column.list_sizes[row] : 1;
              for (std::size_t k = 0; k < n; ++k) page_value_bytes += plain_bytes(leaf[value + k]);
              if (list) page_value_bytes += 1;  // the levels of an empty list
              value += n;
              ++row;
            }
            chunk.num_values += write_page(column, leaf, first_row, row, first_value, value);
          }
          chunk.stats.null_count = chunk.num_values - static_cast<std::int64_t>(leaf.size());
        },
        column.values);
    chunk.total_bytes = file_bytes - chunk.data_page_offset;
    return chunk;
  }

  // Writes rows [first_row, end_row) holding leaf values [first_value,
  // end_value) as one data page; returns its number of levels.
  template <typename T>
  std::int64_t write_page(const Column& column, const std::vector<T>& leaf, std::size_t first_row,
                          std::size_t end_row, std::size_t first_value, std::size_t end_value) {
    std::string body;
    std::size_t levels = end_row - first_row;
    if (column.max_repetition > 0) {
      std::vector<std::uint8_t> repetition;
      std::vector<std::uint8_t> definition;
      for (std::size_t r = first_row; r < end_row; ++r) {
        const std::uint32_t n = column.list_sizes[r];
        if (n == 0) {
          repetition.push_back(0);
          definition.push_back(static_cast<std::uint8_t>(column.empty_list_definition));
        } else {
          repetition.push_back(0);  // 0 starts a row, 1 continues its list
          repetition.insert(repetition.end(), n - 1, 1);
          definition.insert(definition.end(), n, static_cast<std::uint8_t>(column.max_definition));
        }
      }
      levels = repetition.size();
      append_levels(repetition, bit_width_of(column.max_repetition), body);
      if (column.max_definition > 0) {
        append_levels(definition, bit_width_of(column.max_definition), body);
      }
    } else if (column.max_definition > 0) {
      const std::vector<std::uint8_t> definition(levels,
                                                 static_cast<std::uint8_t>(column.max_definition));
      append_levels(definition, bit_width_of(column.max_definition), body);
    }
    append_plain(leaf, first_value, end_value, body);
    if (body.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
        levels > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
      failed = true;  // earlier chunks of this row group are already in the file
      throw ConfigError(where(column) + "one row group page exceeds 2 GiB; lower row_group_rows");
    }
    CompactWriter header;
    header.field_i32(1, pq::DATA_PAGE);
    header.field_i32(2, static_cast<std::int32_t>(body.size()));  // uncompressed size
    header.field_i32(3, static_cast<std::int32_t>(body.size()));  // compressed size: same
    header.field_struct_begin(5);                                 // DataPageHeader
    header.field_i32(1, static_cast<std::int32_t>(levels));
    header.field_i32(2, pq::PLAIN);
    header.field_i32(3, pq::RLE);
    header.field_i32(4, pq::RLE);
    header.struct_end();
    header.struct_end();
    write_all(header.bytes());
    write_all(body);
    return static_cast<std::int64_t>(levels);
  }

  // ConvertedType UTF8 and LogicalType STRING, as pyarrow annotates string leaves.
  static void write_string_annotation(CompactWriter& out) {
    out.field_i32(6, pq::UTF8);
    out.field_struct_begin(10);  // LogicalType union: STRING
    out.field_struct_begin(1);
    out.struct_end();
    out.struct_end();
  }

  void write_schema_element(CompactWriter& out, const Column& column) const {
    const ColumnSpec& spec = column.spec;
    const pq::Repetition repetition = spec.required ? pq::REQUIRED : pq::OPTIONAL;
    if (!is_list(spec.type)) {
      out.element_struct_begin();
      out.field_i32(1, physical_type(spec.type));
      out.field_i32(3, repetition);
      out.field_binary(4, spec.name);
      if (spec.type == ColumnType::String) write_string_annotation(out);
      out.struct_end();
      return;
    }
    // The 3-level list pyarrow writes: <name> (LIST) { repeated group list { element } }.
    out.element_struct_begin();
    out.field_i32(3, repetition);
    out.field_binary(4, spec.name);
    out.field_i32(5, 1);
    out.field_i32(6, pq::LIST);
    out.field_struct_begin(10);  // LogicalType union: LIST
    out.field_struct_begin(3);
    out.struct_end();
    out.struct_end();
    out.struct_end();

    out.element_struct_begin();
    out.field_i32(3, pq::REPEATED);
    out.field_binary(4, "list");
    out.field_i32(5, 1);
    out.struct_end();

    out.element_struct_begin();
    out.field_i32(1, physical_type(spec.type));
    out.field_i32(3, repetition);
    out.field_binary(4, "element");
    if (spec.type == ColumnType::ListString) write_string_annotation(out);
    out.struct_end();
  }

  void write_column_chunk_meta(CompactWriter& out, const Column& column,
                               const ChunkMeta& chunk) const {
    out.element_struct_begin();  // ColumnChunk
    // file_offset is deprecated; parquet-mr writes the chunk's first page offset.
    out.field_i64(2, chunk.data_page_offset);
    out.field_struct_begin(3);  // ColumnMetaData
    out.field_i32(1, physical_type(column.spec.type));
    out.field_list_begin(2, TType::I32, chunk.has_levels ? 2 : 1);
    out.element_i32(pq::PLAIN);
    if (chunk.has_levels) out.element_i32(pq::RLE);
    const bool list = is_list(column.spec.type);
    out.field_list_begin(3, TType::Binary, list ? 3 : 1);
    out.element_binary(column.spec.name);
    if (list) {
      out.element_binary("list");
      out.element_binary("element");
    }
    out.field_i32(4, pq::UNCOMPRESSED);
    out.field_i64(5, chunk.num_values);
    out.field_i64(6, chunk.total_bytes);  // uncompressed
    out.field_i64(7, chunk.total_bytes);  // compressed: same
    out.field_i64(9, chunk.data_page_offset);
    out.field_struct_begin(12);  // Statistics
    out.field_i64(3, chunk.stats.null_count);
    if (chunk.stats.max_value) out.field_binary(5, *chunk.stats.max_value);
    if (chunk.stats.min_value) out.field_binary(6, *chunk.stats.min_value);
    if (chunk.stats.max_value) out.field_bool(7, true);  // is_max_value_exact
    if (chunk.stats.min_value) out.field_bool(8, true);  // is_min_value_exact
    out.struct_end();
    out.struct_end();
    out.struct_end();
  }

  std::string footer() const {
    CompactWriter out;    // FileMetaData
    out.field_i32(1, 1);  // version: only format 1.0 features (v1 pages, PLAIN, RLE levels)
    std::size_t elements = 1;
    for (const auto& column : columns) elements += is_list(column.spec.type) ? 3 : 1;
    out.field_list_begin(2, TType::Struct, elements);
    out.element_struct_begin();  // the root has no repetition (spec)
    out.field_binary(4, "schema");
    out.field_i32(5, static_cast<std::int32_t>(columns.size()));
    out.struct_end();
    for (const auto& column : columns) write_schema_element(out, column);
    out.field_i64(3, rows_appended);
    out.field_list_begin(4, TType::Struct, row_groups.size());
    for (std::size_t g = 0; g < row_groups.size(); ++g) {
      const RowGroupMeta& group = row_groups[g];
      out.element_struct_begin();
      out.field_list_begin(1, TType::Struct, columns.size());
      for (std::size_t c = 0; c < columns.size(); ++c) {
        write_column_chunk_meta(out, columns[c], group.columns[c]);
      }
      out.field_i64(2, group.total_bytes);
      out.field_i64(3, group.num_rows);
      out.field_i64(5, group.file_offset);
      out.field_i64(6, group.total_bytes);
      if (g <= static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max())) {
        out.field_i16(7, static_cast<std::int16_t>(g));
      }
      out.struct_end();
    }
    if (!options.key_value_metadata.empty()) {
      out.field_list_begin(5, TType::Struct, options.key_value_metadata.size());
      for (const auto& [key, value] : options.key_value_metadata) {
        out.element_struct_begin();
        out.field_binary(1, key);
        out.field_binary(2, value);
        out.struct_end();
      }
    }
    out.field_binary(6, kCreatedBy);
    // TYPE_DEFINED_ORDER for every leaf: without it readers (Arrow) ignore min_value/max_value.
    out.field_list_begin(7, TType::Struct, columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      out.element_struct_begin();
      out.field_struct_begin(1);
      out.struct_end();
      out.struct_end();
    }
    out.struct_end();
    return out.bytes();
  }
};

ParquetWriter::ParquetWriter(std::filesystem::path path, std::vector<ColumnSpec> schema,
                             ParquetWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.path = std::move(path);
  w.options = std::move(options);
  const std::string file = w.path.string() + ": ";
  if (schema.empty()) throw ConfigError(file + "a Parquet file needs at least one column");
  if (w.options.row_group_rows == 0) throw ConfigError(file + "row_group_rows must be at least 1");
  if (w.options.row_group_bytes == 0)
    throw ConfigError(file + "row_group_bytes must be at least 1");
  if (w.options.page_bytes == 0) throw ConfigError(file + "page_bytes must be at least 1");
  std::set<std::string> seen;
  for (const auto& spec : schema) {
    if (spec.name.empty()) throw ConfigError(file + "a column has an empty name");
    if (!seen.insert(spec.name).second)
      throw ConfigError(file + "duplicate column '" + spec.name + "'");
    Column column;
    column.spec = spec;
    column.values = empty_leaf(spec.type);
    if (is_list(spec.type)) {
      // Optional outer group and element add one level each; the repeated group always does.
      column.max_repetition = 1;
      column.empty_list_definition = spec.required ? 0 : 1;
      column.max_definition = spec.required ? 1 : 3;
    } else {
      column.max_definition = spec.required ? 0 : 1;
    }
    w.columns.push_back(std::move(column));
  }
  w.schema = std::move(schema);
  w.fd = ::open(w.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (w.fd < 0) throw IoError(io_message(w.path, "cannot create Parquet file"));
  w.write_all(std::string(kMagic, kMagicBytes));
}

ParquetWriter::~ParquetWriter() {
  if (impl_ && impl_->fd >= 0) ::close(impl_->fd);  // footerless: readers reject the file
}

ParquetWriter::ParquetWriter(ParquetWriter&&) noexcept = default;

ParquetWriter& ParquetWriter::operator=(ParquetWriter&& other) noexcept {
  if (this != &other) {
    if (impl_ && impl_->fd >= 0) ::close(impl_->fd);
    impl_ = std::move(other.impl_);
  }
  return *this;
}

const std::filesystem::path& ParquetWriter::path() const {
  return impl_->path;
}
const std::vector<ColumnSpec>& ParquetWriter::schema() const {
  return impl_->schema;
}
std::int64_t ParquetWriter::rows() const {
  return impl_->rows_appended;
}
std::size_t ParquetWriter::row_groups_written() const {
  return impl_->row_groups.size();
}
bool ParquetWriter::is_closed() const {
  return impl_->closed;
}

void ParquetWriter::append_columns(const std::vector<ColumnValues>& batch) {
  Impl& w = *impl_;
  w.check_usable();
  if (batch.size() != w.columns.size()) {
    throw ConfigError(w.path.string() + ": a batch has " + std::to_string(batch.size()) +
                      " columns, the schema " + std::to_string(w.columns.size()));
  }
  std::size_t rows = 0;
  for (std::size_t c = 0; c < batch.size(); ++c) {
    const Column& column = w.columns[c];
    if (batch[c].index() != alternative_of(column.spec.type)) {
      throw ConfigError(w.where(column) + "is " + column_type_name(column.spec.type) +
                        " but the batch holds " + kAlternativeNames[batch[c].index()] + " values");
    }
    const std::size_t n = std::visit([](const auto& v) { return v.size(); }, batch[c]);
    if (c == 0) {
      rows = n;
    } else if (n != rows) {
      throw ConfigError(w.where(column) + "has " + std::to_string(n) + " rows, column '" +
                        w.columns[0].spec.name + "' " + std::to_string(rows));
    }
    std::visit(
        [&](const auto& values) {
          using Row = typename std::decay_t<decltype(values)>::value_type;
          if constexpr (!std::is_same_v<Row, bool> && !std::is_same_v<Row, std::string> &&
                        !std::is_arithmetic_v<Row>) {
            for (const auto& list : values) w.check_list_size(column, list.size());
          }
        },
        batch[c]);
  }
  std::size_t row = 0;
  while (row < rows) {
    // Take rows until the row group is full by count or by bytes (but always
    // at least one row into an empty group, however large).
    std::size_t end = row;
    std::size_t bytes = 0;
    while (end < rows && w.buffered_rows + (end - row) < w.options.row_group_rows) {
      const std::size_t b = w.row_bytes(batch, end);
      if (w.buffered_rows + (end - row) > 0 &&
          w.buffered_bytes + bytes + b > w.options.row_group_bytes) {
        break;
      }
      bytes += b;
      ++end;
    }
    for (std::size_t c = 0; c < batch.size(); ++c) w.buffer_rows(w.columns[c], batch[c], row, end);
    w.buffered_rows += end - row;
    w.buffered_bytes += bytes;
    w.rows_appended += static_cast<std::int64_t>(end - row);
    if (end < rows || w.buffered_rows >= w.options.row_group_rows ||
        w.buffered_bytes >= w.options.row_group_bytes) {
      w.write_row_group();
    }
    row = end;
  }
}

void ParquetWriter::append_row(const std::vector<Value>& row) {
  Impl& w = *impl_;
  w.check_usable();
  if (row.size() != w.columns.size()) {
    throw ConfigError(w.path.string() + ": a row has " + std::to_string(row.size()) +
                      " values, the schema " + std::to_string(w.columns.size()) + " columns");
  }
  std::size_t bytes = 0;
  for (std::size_t c = 0; c < row.size(); ++c) {
    const Column& column = w.columns[c];
    if (row[c].index() != alternative_of(column.spec.type)) {
      throw ConfigError(w.where(column) + "is " + column_type_name(column.spec.type) +
                        " but the row holds a " + kAlternativeNames[row[c].index()] + " value");
    }
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (!std::is_arithmetic_v<V> && !std::is_same_v<V, std::string>) {
            w.check_list_size(column, v.size());
          }
        },
        row[c]);
    bytes += w.value_bytes(row[c]);
  }
  if (w.buffered_rows > 0 && w.buffered_bytes + bytes > w.options.row_group_bytes)
    w.write_row_group();
  for (std::size_t c = 0; c < row.size(); ++c) w.buffer_value(w.columns[c], row[c]);
  ++w.buffered_rows;
  w.buffered_bytes += bytes;
  ++w.rows_appended;
  if (w.buffered_rows >= w.options.row_group_rows ||
      w.buffered_bytes >= w.options.row_group_bytes) {
    w.write_row_group();
  }
}

void ParquetWriter::flush_row_group() {
  impl_->check_usable();
  impl_->write_row_group();
}

void ParquetWriter::close() {
  Impl& w = *impl_;
  w.check_usable();
  w.write_row_group();
  const std::string meta = w.footer();
  std::string tail = meta;
  append_raw(tail, static_cast<std::uint32_t>(meta.size()));
  tail.append(kMagic, kMagicBytes);
  w.write_all(tail);
  if (w.options.sync_on_close && ::fdatasync(w.fd) != 0) {
    w.failed = true;
    throw IoError(io_message(w.path, "fdatasync failed"));
  }
  const int fd = w.fd;
  w.fd = -1;
  if (::close(fd) != 0) {  // NFS and some FUSE file systems report write errors only here
    w.failed = true;
    throw IoError(io_message(w.path, "close failed"));
  }
  w.closed = true;
}

}  // namespace seedumi::parquet
