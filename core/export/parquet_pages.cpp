// Parquet data pages and column chunk statistics (core/export/parquet_format.hpp):
// the column layout a ColumnType gives, page boundaries, RLE / bit-packed
// levels, PLAIN values, the page header, min/max.
#include <bit>
#include <cmath>

#include "core/export/parquet_format.hpp"
#include "core/export/thrift_compact.hpp"

namespace seedumi::parquet {

// Values are copied to the file as they lie in memory (PLAIN is little-endian).
static_assert(std::endian::native == std::endian::little,
              "the Parquet writer assumes little-endian");

const char* column_type_name(ColumnType type) {
  return detail::kAlternativeNames[detail::alternative_of(type)];
}

bool is_list(ColumnType type) {
  return type == ColumnType::ListFloat32 || type == ColumnType::ListFloat64 ||
         type == ColumnType::ListInt64 || type == ColumnType::ListString;
}

namespace detail {

namespace {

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

}  // namespace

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

Column make_column(const ColumnSpec& spec) {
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
  return column;
}

std::vector<PageRange> page_ranges(const Column& column, std::size_t rows, std::size_t page_bytes) {
  std::vector<PageRange> pages;
  std::visit(
      [&](const auto& leaf) {
        const bool list = is_list(column.spec.type);
        std::size_t row = 0;
        std::size_t value = 0;
        while (row < rows) {
          PageRange page{.first_row = row, .first_value = value};
          std::size_t page_value_bytes = 0;
          while (row < rows && page_value_bytes < page_bytes) {
            const std::size_t n = list ? column.list_sizes[row] : 1;
            for (std::size_t k = 0; k < n; ++k) page_value_bytes += plain_bytes(leaf[value + k]);
            if (list) page_value_bytes += 1;  // the levels of an empty list
            value += n;
            ++row;
          }
          page.end_row = row;
          page.end_value = value;
          pages.push_back(page);
        }
      },
      column.values);
  return pages;
}

std::string encode_page_body(const Column& column, const PageRange& page, std::size_t& levels) {
  std::string body;
  levels = page.end_row - page.first_row;
  if (column.max_repetition > 0) {
    std::vector<std::uint8_t> repetition;
    std::vector<std::uint8_t> definition;
    for (std::size_t r = page.first_row; r < page.end_row; ++r) {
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
  std::visit([&](const auto& leaf) { append_plain(leaf, page.first_value, page.end_value, body); },
             column.values);
  return body;
}

std::string encode_page_header(std::size_t body_bytes, std::size_t levels) {
  thrift::CompactWriter header;
  header.field_i32(1, pq::DATA_PAGE);
  header.field_i32(2, static_cast<std::int32_t>(body_bytes));  // uncompressed size
  header.field_i32(3, static_cast<std::int32_t>(body_bytes));  // compressed size: same
  header.field_struct_begin(5);                                // DataPageHeader
  header.field_i32(1, static_cast<std::int32_t>(levels));
  header.field_i32(2, pq::PLAIN);
  header.field_i32(3, pq::RLE);
  header.field_i32(4, pq::RLE);
  header.struct_end();
  header.struct_end();
  return header.bytes();
}

Statistics leaf_statistics(const LeafValues& values) {
  Statistics stats;
  std::visit([&](const auto& leaf) { fill_min_max(leaf, stats); }, values);
  return stats;
}

std::size_t leaf_count(const LeafValues& values) {
  return std::visit([](const auto& leaf) { return leaf.size(); }, values);
}

}  // namespace detail

}  // namespace seedumi::parquet
