// The Parquet footer (core/export/parquet_format.hpp): FileMetaData with the
// schema pyarrow writes for the same Arrow types, the column chunks of every
// row group with their statistics, and the key/value metadata.
#include <limits>

#include "core/export/parquet_format.hpp"
#include "core/export/thrift_compact.hpp"

namespace seedumi::parquet::detail {

namespace {

using thrift::CompactWriter;
using TType = CompactWriter::Type;

constexpr const char* kCreatedBy = "seedumi parquet writer";

// ConvertedType UTF8 and LogicalType STRING, as pyarrow annotates string leaves.
void write_string_annotation(CompactWriter& out) {
  out.field_i32(6, pq::UTF8);
  out.field_struct_begin(10);  // LogicalType union: STRING
  out.field_struct_begin(1);
  out.struct_end();
  out.struct_end();
}

void write_schema_element(CompactWriter& out, const Column& column) {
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

void write_column_chunk_meta(CompactWriter& out, const Column& column, const ChunkMeta& chunk) {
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

}  // namespace

std::string encode_footer(
    const std::vector<Column>& columns, const std::vector<RowGroupMeta>& row_groups,
    std::int64_t num_rows,
    const std::vector<std::pair<std::string, std::string>>& key_value_metadata) {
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
  out.field_i64(3, num_rows);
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
  if (!key_value_metadata.empty()) {
    out.field_list_begin(5, TType::Struct, key_value_metadata.size());
    for (const auto& [key, value] : key_value_metadata) {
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

}  // namespace seedumi::parquet::detail
