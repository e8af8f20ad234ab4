// The ReplayBuffer writer (core/export/zarr_writer.hpp): arrays, chunks and
// episodes. The zarr v2 metadata and codec are in zarr_metadata.cpp, the
// folder and zip stores in zarr_store.cpp.
#include "core/export/zarr_writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "core/errors.hpp"
#include "core/export/zarr_metadata.hpp"
#include "core/export/zarr_store.hpp"

namespace seedumi {

using zarr_detail::check_key;
using zarr_detail::compressor_text;
using zarr_detail::dtype_size_bytes;
using zarr_detail::episode_ends_zarray;
using zarr_detail::ExistingArray;
using zarr_detail::kMaxChunkBytes;
using zarr_detail::make_directory_store;
using zarr_detail::make_zip_store;
using zarr_detail::new_zarray;
using zarr_detail::read_chunk;
using zarr_detail::read_existing_array;
using zarr_detail::shape_text;
using zarr_detail::Store;
using zarr_detail::zstd_compress;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ArrayState {
  ZarrArraySpec spec;
  std::size_t row_bytes = 0;
  std::vector<std::uint8_t> chunk;      // the chunk being filled, chunk_rows rows long
  std::uint64_t chunk_first_row = 0;    // a multiple of rows_per_chunk
  std::uint64_t chunk_filled_rows = 0;  // rows of `chunk` holding data
  std::optional<json> existing_zarray;
  char separator = '.';

  std::uint64_t rows() const { return chunk_first_row + chunk_filled_rows; }
  std::string chunk_key(std::uint64_t index) const {
    std::string k = "data/" + spec.key + "/" + std::to_string(index);
    for (std::size_t i = 0; i < spec.row_shape.size(); ++i) k += std::string(1, separator) + "0";
    return k;
  }
};

}  // namespace

struct ZarrReplayBufferWriter::Impl {
  fs::path root;
  ZarrStoreKind kind;
  std::unique_ptr<Store> store;
  ZSTD_CCtx* cctx = nullptr;
  std::vector<ArrayState> arrays;
  std::map<std::string, ExistingArray> existing;  // Append: data/<key> found on disk
  std::vector<std::int64_t> episode_ends;
  std::uint64_t total_steps = 0;
  bool closed = false;

  ~Impl() {
    if (cctx != nullptr) ZSTD_freeCCtx(cctx);
  }

  std::string where(const std::string& key) const { return root.string() + ": data/" + key; }

  ArrayState& array(std::string_view key) {
    for (auto& a : arrays) {
      if (a.spec.key == key) return a;
    }
    throw ConfigError(where(std::string(key)) + " was not defined (define_array first)");
  }

  void require_open() const {
    if (closed) throw ConfigError(root.string() + ": zarr writer is closed");
  }

  // An existing array left undefined would fall behind the step count.
  void require_existing_defined() const {
    for (const auto& [key, e] : existing) {
      const bool defined = std::any_of(arrays.begin(), arrays.end(),
                                       [&](const ArrayState& a) { return a.spec.key == key; });
      if (!defined) {
        throw ConfigError(where(key) + " exists in the dataset but was not defined for appending");
      }
    }
  }

  void load_existing() {
    const fs::path ends_path = root / "meta" / "episode_ends" / ".zarray";
    if (!fs::exists(root / ".zgroup") || !fs::exists(ends_path)) {
      throw FormatError(root.string() + ": not a ReplayBuffer (no .zgroup or meta/episode_ends)");
    }
    const ExistingArray ends = read_existing_array(ends_path, "meta/episode_ends");
    if (ends.dtype != ZarrDtype::Int64 || ends.shape.size() != 1) {
      throw FormatError(ends_path.string() + ": episode_ends is not a 1-D int64 array");
    }
    const std::uint64_t count = ends.shape[0];
    for (std::uint64_t first = 0; first < count; first += ends.rows_per_chunk) {
      const fs::path chunk_path =
          root / "meta" / "episode_ends" / std::to_string(first / ends.rows_per_chunk);
      const auto raw = read_chunk(chunk_path, ends.compressor, ends.rows_per_chunk * 8);
      const std::uint64_t n = std::min(ends.rows_per_chunk, count - first);
      for (std::uint64_t i = 0; i < n; ++i) {
        std::int64_t v = 0;
        std::memcpy(&v, raw.data() + i * 8, 8);
        episode_ends.push_back(v);
      }
    }
    for (std::size_t i = 0; i < episode_ends.size(); ++i) {
      const std::int64_t previous = i == 0 ? 0 : episode_ends[i - 1];
      if (episode_ends[i] < previous) {
        throw FormatError(ends_path.parent_path().string() + ": episode_ends decrease at index " +
                          std::to_string(i));
      }
    }
    total_steps = episode_ends.empty() ? 0 : static_cast<std::uint64_t>(episode_ends.back());
    const fs::path data = root / "data";
    if (!fs::exists(data)) return;
    for (const auto& entry : fs::directory_iterator(data)) {
      const fs::path zarray = entry.path() / ".zarray";
      if (!entry.is_directory() || !fs::exists(zarray)) continue;
      const std::string key = entry.path().filename().string();
      ExistingArray a = read_existing_array(zarray, "data/" + key);
      if (a.shape[0] != total_steps) {
        throw FormatError(where(key) + " has " + std::to_string(a.shape[0]) +
                          " steps, episode_ends says " + std::to_string(total_steps));
      }
      existing.emplace(key, std::move(a));
    }
  }

  void write_chunk(ArrayState& a, std::uint64_t rows_with_data) {
    // The padding past the data is the fill value (0), as zarr expects at the edge.
    const std::size_t data_bytes = rows_with_data * a.row_bytes;
    std::fill(a.chunk.begin() + static_cast<std::ptrdiff_t>(data_bytes), a.chunk.end(), 0);
    const std::string key = a.chunk_key(a.chunk_first_row / a.spec.rows_per_chunk);
    if (a.spec.compressor.kind == ZarrCompressor::Kind::Zstd) {
      store->put(key, zstd_compress(cctx, a.chunk, a.spec.compressor.level, where(a.spec.key)));
    } else {
      store->put(key, a.chunk);
    }
  }

  void append_bytes(std::string_view key, ZarrDtype given, const std::uint8_t* data,
                    std::size_t size_bytes) {
    require_open();
    require_existing_defined();
    ArrayState& a = array(key);
    if (given != a.spec.dtype) {
      throw ConfigError(where(a.spec.key) + " is " + std::string(zarr_dtype_string(a.spec.dtype)) +
                        ", rows given as " + std::string(zarr_dtype_string(given)));
    }
    if (size_bytes % a.row_bytes != 0) {
      throw ConfigError(where(a.spec.key) + ": " +
                        std::to_string(size_bytes / dtype_size_bytes(given)) +
                        " values are not whole rows of " + shape_text(a.spec.row_shape));
    }
    const std::size_t chunk_bytes = a.chunk.size();
    while (size_bytes > 0) {
      const std::size_t filled_bytes = a.chunk_filled_rows * a.row_bytes;
      const std::size_t n = std::min(size_bytes, chunk_bytes - filled_bytes);
      std::memcpy(a.chunk.data() + filled_bytes, data, n);
      a.chunk_filled_rows += n / a.row_bytes;
      data += n;
      size_bytes -= n;
      if (a.chunk_filled_rows == a.spec.rows_per_chunk) {
        write_chunk(a, a.spec.rows_per_chunk);
        a.chunk_first_row += a.spec.rows_per_chunk;
        a.chunk_filled_rows = 0;
      }
    }
  }

  void put_json(const std::string& key, const json& value) {
    const std::string text = value.dump(4) + "\n";
    store->put(key, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  }

  void close() {
    for (auto& a : arrays) {
      // Rows past total_steps belong to an episode that was never ended.
      if (a.chunk_first_row < total_steps) write_chunk(a, total_steps - a.chunk_first_row);
    }
    const json group = {{"zarr_format", 2}};
    put_json(".zgroup", group);
    put_json("data/.zgroup", group);
    put_json("meta/.zgroup", group);
    for (const auto& a : arrays) {
      json zarray = a.existing_zarray ? *a.existing_zarray : new_zarray(a.spec, total_steps);
      zarray["shape"][0] = total_steps;
      put_json("data/" + a.spec.key + "/.zarray", zarray);
    }
    // episode_ends last: a crash before this line leaves the old episodes
    // intact, since ReplayBuffer reads data only up to episode_ends[-1].
    const std::uint64_t count = episode_ends.size();
    if (count > 0) {
      store->put("meta/episode_ends/0",
                 std::span(reinterpret_cast<const std::uint8_t*>(episode_ends.data()), count * 8));
    }
    put_json("meta/episode_ends/.zarray", episode_ends_zarray(count));
    store->finish();
    closed = true;
  }
};

ZarrReplayBufferWriter::ZarrReplayBufferWriter(fs::path root_path, ZarrStoreKind kind,
                                               ZarrWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->root = std::move(root_path);
  impl_->kind = kind;
  impl_->cctx = ZSTD_createCCtx();
  if (impl_->cctx == nullptr)
    throw IoError(impl_->root.string() + ": cannot allocate a zstd context");
  const fs::path& root = impl_->root;
  std::error_code exists_ec;
  const bool exists = fs::exists(root, exists_ec);
  if (exists_ec) throw IoError(root.string() + ": cannot inspect: " + exists_ec.message());
  if (kind == ZarrStoreKind::Zip) {
    if (options.mode == ZarrOpenMode::Append) {
      throw ConfigError(root.string() +
                        ": a zip store cannot be appended to; use a directory store");
    }
    if (exists)
      throw ConfigError(root.string() + ": already exists; remove it or choose another name");
    impl_->store = make_zip_store(root);
    return;
  }
  if (options.mode == ZarrOpenMode::Append && exists) {
    try {
      impl_->load_existing();
    } catch (const fs::filesystem_error& e) {
      throw IoError(root.string() + ": cannot read the existing dataset: " + e.what());
    }
    impl_->store = make_directory_store(root, false);
    return;
  }
  if (exists)
    throw ConfigError(root.string() + ": already exists; remove it or open it in Append mode");
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw IoError(root.string() + ": cannot create: " + ec.message());
  impl_->store = make_directory_store(root, true);
}

ZarrReplayBufferWriter::~ZarrReplayBufferWriter() {
  if (impl_ && !impl_->closed && impl_->store) impl_->store->abandon();
}

ZarrReplayBufferWriter::ZarrReplayBufferWriter(ZarrReplayBufferWriter&&) noexcept = default;
ZarrReplayBufferWriter& ZarrReplayBufferWriter::operator=(ZarrReplayBufferWriter&& other) noexcept {
  if (this != &other) {
    if (impl_ && !impl_->closed && impl_->store) impl_->store->abandon();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

void ZarrReplayBufferWriter::define_array(const ZarrArraySpec& spec) {
  Impl& m = *impl_;
  m.require_open();
  check_key(spec.key);
  const std::string where = m.where(spec.key);
  for (const auto& a : m.arrays) {
    if (a.spec.key == spec.key) throw ConfigError(where + " is defined twice");
  }
  if (spec.rows_per_chunk == 0) throw ConfigError(where + ": rows_per_chunk must be at least 1");
  if (spec.compressor.kind == ZarrCompressor::Kind::Zstd &&
      (spec.compressor.level < 1 || spec.compressor.level > ZSTD_maxCLevel())) {
    throw ConfigError(where + ": zstd level " + std::to_string(spec.compressor.level) +
                      " is outside 1.." + std::to_string(ZSTD_maxCLevel()));
  }
  std::uint64_t row_bytes = dtype_size_bytes(spec.dtype);
  for (const auto d : spec.row_shape) {
    if (d == 0) throw ConfigError(where + ": row shape " + shape_text(spec.row_shape) + " has a 0");
    row_bytes *= d;
    if (row_bytes > kMaxChunkBytes) break;
  }
  if (row_bytes > kMaxChunkBytes || spec.rows_per_chunk > kMaxChunkBytes / row_bytes) {
    throw ConfigError(where + ": a chunk of " + std::to_string(spec.rows_per_chunk) +
                      " rows exceeds 2 GiB; use fewer rows per chunk");
  }
  ArrayState a;
  a.spec = spec;
  a.row_bytes = row_bytes;
  a.chunk.assign(spec.rows_per_chunk * row_bytes, 0);
  if (const auto it = m.existing.find(spec.key); it != m.existing.end()) {
    const ExistingArray& e = it->second;
    const std::vector<std::uint64_t> row_shape(e.shape.begin() + 1, e.shape.end());
    if (e.dtype != spec.dtype || row_shape != spec.row_shape ||
        e.rows_per_chunk != spec.rows_per_chunk || !(e.compressor == spec.compressor)) {
      throw ConfigError(where + " does not match the existing array: it is " +
                        std::string(zarr_dtype_string(e.dtype)) + " rows " + shape_text(row_shape) +
                        ", " + std::to_string(e.rows_per_chunk) + " rows per chunk, " +
                        compressor_text(e.compressor) + "; given " +
                        std::string(zarr_dtype_string(spec.dtype)) + " rows " +
                        shape_text(spec.row_shape) + ", " + std::to_string(spec.rows_per_chunk) +
                        " rows per chunk, " + compressor_text(spec.compressor));
    }
    a.existing_zarray = e.zarray;
    a.separator = e.separator;
    const std::uint64_t rows = e.shape[0];
    a.chunk_first_row = rows / spec.rows_per_chunk * spec.rows_per_chunk;
    a.chunk_filled_rows = rows - a.chunk_first_row;
    if (a.chunk_filled_rows > 0) {
      // Continue the trailing partial chunk; it is rewritten once it fills or at close.
      const std::uint64_t index = a.chunk_first_row / spec.rows_per_chunk;
      const auto raw = read_chunk(m.root / a.chunk_key(index), spec.compressor, a.chunk.size());
      std::copy(raw.begin(),
                raw.begin() + static_cast<std::ptrdiff_t>(a.chunk_filled_rows * row_bytes),
                a.chunk.begin());
    }
  } else if (m.total_steps > 0) {
    throw ConfigError(where + " is new, but the dataset already holds " +
                      std::to_string(m.total_steps) + " steps without it");
  }
  m.arrays.push_back(std::move(a));
}

void ZarrReplayBufferWriter::append_rows(std::string_view key,
                                         std::span<const std::uint8_t> values) {
  impl_->append_bytes(key, ZarrDtype::UInt8, values.data(), values.size_bytes());
}
void ZarrReplayBufferWriter::append_rows(std::string_view key,
                                         std::span<const std::int32_t> values) {
  impl_->append_bytes(key, ZarrDtype::Int32, reinterpret_cast<const std::uint8_t*>(values.data()),
                      values.size_bytes());
}
void ZarrReplayBufferWriter::append_rows(std::string_view key,
                                         std::span<const std::int64_t> values) {
  impl_->append_bytes(key, ZarrDtype::Int64, reinterpret_cast<const std::uint8_t*>(values.data()),
                      values.size_bytes());
}
void ZarrReplayBufferWriter::append_rows(std::string_view key, std::span<const float> values) {
  impl_->append_bytes(key, ZarrDtype::Float32, reinterpret_cast<const std::uint8_t*>(values.data()),
                      values.size_bytes());
}
void ZarrReplayBufferWriter::append_rows(std::string_view key, std::span<const double> values) {
  impl_->append_bytes(key, ZarrDtype::Float64, reinterpret_cast<const std::uint8_t*>(values.data()),
                      values.size_bytes());
}

void ZarrReplayBufferWriter::end_episode() {
  Impl& m = *impl_;
  m.require_open();
  m.require_existing_defined();
  if (m.arrays.empty()) throw ConfigError(m.root.string() + ": end_episode with no arrays defined");
  const std::uint64_t length = m.arrays.front().rows() - m.total_steps;
  for (const auto& a : m.arrays) {
    const std::uint64_t rows = a.rows() - m.total_steps;
    if (rows != length) {
      throw ConfigError(m.where(a.spec.key) + " got " + std::to_string(rows) +
                        " rows this episode, data/" + m.arrays.front().spec.key + " got " +
                        std::to_string(length));
    }
  }
  if (length == 0) throw ConfigError(m.root.string() + ": end_episode of an episode without rows");
  m.total_steps += length;
  m.episode_ends.push_back(static_cast<std::int64_t>(m.total_steps));
}

void ZarrReplayBufferWriter::close() {
  impl_->require_open();
  impl_->close();
}

bool ZarrReplayBufferWriter::is_closed() const {
  return impl_->closed;
}
const fs::path& ZarrReplayBufferWriter::root_path() const {
  return impl_->root;
}
std::uint64_t ZarrReplayBufferWriter::total_steps() const {
  return impl_->total_steps;
}
std::uint64_t ZarrReplayBufferWriter::episode_count() const {
  return impl_->episode_ends.size();
}

}  // namespace seedumi
