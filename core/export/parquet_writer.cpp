// The Parquet writer (core/export/parquet_writer.hpp): schema checks, buffering rows per column,
// row groups by count and bytes, and the file (magic, pages, footer, sync). The bytes of pages and
// footer come from parquet_pages.cpp and parquet_footer.cpp.
#include "core/export/parquet_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <set>
#include <type_traits>

#include "core/errors.hpp"
#include "core/export/parquet_format.hpp"

namespace seedumi::parquet {

namespace {

using detail::alternative_of;
using detail::ChunkMeta;
using detail::Column;
using detail::kAlternativeNames;
using detail::list_bytes;
using detail::plain_bytes;
using detail::RowGroupMeta;

constexpr char kMagic[] = "PAR1";
constexpr std::size_t kMagicBytes = 4;

std::string io_message(const std::filesystem::path& path, const std::string& what) {
  return path.string() + ": " + what + ": " + std::strerror(errno);
}

}  // namespace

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
    chunk.stats = detail::leaf_statistics(column.values);
    for (const auto& page : detail::page_ranges(column, buffered_rows, options.page_bytes)) {
      std::size_t levels = 0;
      const std::string body = detail::encode_page_body(column, page, levels);
      if (body.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
          levels > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        failed = true;  // earlier chunks of this row group are already in the file
        throw ConfigError(where(column) + "one row group page exceeds 2 GiB; lower row_group_rows");
      }
      write_all(detail::encode_page_header(body.size(), levels));
      write_all(body);
      chunk.num_values += static_cast<std::int64_t>(levels);
    }
    chunk.stats.null_count =
        chunk.num_values - static_cast<std::int64_t>(detail::leaf_count(column.values));
    chunk.total_bytes = file_bytes - chunk.data_page_offset;
    return chunk;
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
    w.columns.push_back(detail::make_column(spec));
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
  const std::string meta =
      detail::encode_footer(w.columns, w.row_groups, w.rows_appended, w.options.key_value_metadata);
  std::string tail = meta;
  detail::append_raw(tail, static_cast<std::uint32_t>(meta.size()));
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
