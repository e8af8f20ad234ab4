#include "core/export/zarr_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Chunks are written as the host's bytes and declared little-endian ("<f4").
static_assert(std::endian::native == std::endian::little,
              "zarr export assumes a little-endian host");

// numcodecs and Blosc refuse buffers past 2 GiB; a chunk that large is a mistake anyway.
constexpr std::uint64_t kMaxChunkBytes = (std::uint64_t{1} << 31) - 1;

std::string errno_text() {
  return std::strerror(errno);
}

std::size_t dtype_size_bytes(ZarrDtype dtype) {
  switch (dtype) {
    case ZarrDtype::UInt8:
      return 1;
    case ZarrDtype::Int32:
    case ZarrDtype::Float32:
      return 4;
    case ZarrDtype::Int64:
    case ZarrDtype::Float64:
      return 8;
  }
  return 0;
}

std::optional<ZarrDtype> parse_dtype(const std::string& text) {
  for (const auto d : {ZarrDtype::UInt8, ZarrDtype::Int32, ZarrDtype::Int64, ZarrDtype::Float32,
                       ZarrDtype::Float64}) {
    if (text == zarr_dtype_string(d)) return d;
  }
  if (text == "<u1") return ZarrDtype::UInt8;  // numpy spells uint8 either way
  return std::nullopt;
}

bool is_float(ZarrDtype dtype) {
  return dtype == ZarrDtype::Float32 || dtype == ZarrDtype::Float64;
}

json compressor_json(const ZarrCompressor& c) {
  if (c.kind == ZarrCompressor::Kind::None) return nullptr;
  return {{"id", "zstd"}, {"level", c.level}};
}

std::string compressor_text(const ZarrCompressor& c) {
  return c.kind == ZarrCompressor::Kind::None ? "none" : "zstd(" + std::to_string(c.level) + ")";
}

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + ")";
}

void write_all(int fd, const std::uint8_t* data, std::size_t size, const std::string& what) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(what + ": write failed: " + errno_text());
    }
    done += static_cast<std::size_t>(n);
  }
}

// ---------------------------------------------------------------- zstd

std::vector<std::uint8_t> zstd_compress(ZSTD_CCtx* cctx, std::span<const std::uint8_t> raw,
                                        int level, const std::string& what) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(raw.size()));
  const std::size_t n =
      ZSTD_compressCCtx(cctx, out.data(), out.size(), raw.data(), raw.size(), level);
  if (ZSTD_isError(n))
    throw FormatError(what + ": zstd compression failed: " + ZSTD_getErrorName(n));
  out.resize(n);
  // numcodecs 0.11's Zstd.decode sizes its output from the frame header.
  if (ZSTD_getFrameContentSize(out.data(), out.size()) != raw.size()) {
    throw FormatError(what + ": zstd frame lacks its content size");
  }
  return out;
}

std::vector<std::uint8_t> zstd_decompress(std::span<const std::uint8_t> frame,
                                          const std::string& what) {
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN || size > kMaxChunkBytes) {
    throw FormatError(what + ": not a zstd frame with a known content size");
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(n) || n != out.size()) throw FormatError(what + ": corrupt zstd chunk");
  return out;
}

// ---------------------------------------------------------------- stores

// The zarr key/value interface, reduced to what a streaming writer needs.
class Store {
 public:
  virtual ~Store() = default;
  virtual void put(const std::string& key, std::span<const std::uint8_t> value) = 0;
  virtual void finish() = 0;   // everything durable under the final name
  virtual void abandon() = 0;  // best effort, never throws
};

class DirectoryStore final : public Store {
 public:
  DirectoryStore(fs::path root, bool remove_on_abandon)
      : root_(std::move(root)), remove_on_abandon_(remove_on_abandon) {}

  void put(const std::string& key, std::span<const std::uint8_t> value) override {
    const fs::path path = root_ / key;
    const fs::path folder = path.parent_path();
    if (!made_folders_.contains(folder.string())) {
      std::error_code ec;
      fs::create_directories(folder, ec);
      if (ec) throw IoError(folder.string() + ": cannot create: " + ec.message());
      made_folders_.insert(folder.string());
    }
    // tmp + rename: a rewritten trailing chunk is never seen half written.
    const std::string tmp = path.string() + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(tmp + ": cannot create: " + errno_text());
    try {
      write_all(fd, value.data(), value.size(), tmp);
    } catch (...) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw;
    }
    if (::close(fd) != 0) {
      const std::string why = errno_text();
      ::unlink(tmp.c_str());
      throw IoError(tmp + ": close failed: " + why);
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const std::string why = errno_text();
      ::unlink(tmp.c_str());
      throw IoError(path.string() + ": rename failed: " + why);
    }
  }

  void finish() override {
    // One syncfs instead of an fsync per chunk file: thousands of image chunks.
    const int fd = ::open(root_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw IoError(root_.string() + ": cannot open to sync: " + errno_text());
    const int rc = ::syncfs(fd);
    const std::string why = errno_text();
    ::close(fd);
    if (rc != 0) throw IoError(root_.string() + ": syncfs failed: " + why);
  }

  void abandon() override {
    if (!remove_on_abandon_) return;
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

 private:
  fs::path root_;
  bool remove_on_abandon_;
  std::set<std::string> made_folders_;
};

constexpr std::array<std::uint32_t, 256> make_crc32_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrc32Table = make_crc32_table();

std::uint32_t crc32_of(std::span<const std::uint8_t> data) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (const std::uint8_t b : data) c = kCrc32Table[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

// Little-endian field packing for zip headers.
class Bytes {
 public:
  Bytes& u16(std::uint64_t v) { return put(v, 2); }
  Bytes& u32(std::uint64_t v) { return put(v, 4); }
  Bytes& u64(std::uint64_t v) { return put(v, 8); }
  Bytes& text(const std::string& s) {
    data_.insert(data_.end(), s.begin(), s.end());
    return *this;
  }
  Bytes& bytes(const std::vector<std::uint8_t>& b) {
    data_.insert(data_.end(), b.begin(), b.end());
    return *this;
  }
  const std::vector<std::uint8_t>& data() const { return data_; }

 private:
  Bytes& put(std::uint64_t v, int width) {
    for (int i = 0; i < width; ++i) data_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t> data_;
};

// A plain zip, every entry STORED, written front to back: zarr's ZipStore
// (Python's zipfile) reads it. Zip64 records are added where a size, an
// offset or the entry count outgrows the classic fields.
class ZipStore final : public Store {
 public:
  explicit ZipStore(fs::path final_path)
      : final_path_(std::move(final_path)), tmp_path_(final_path_.string() + ".tmp") {
    fd_ = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(tmp_path_.string() + ": cannot create: " + errno_text());
  }
  ~ZipStore() override {
    if (fd_ >= 0) ::close(fd_);
  }
  ZipStore(const ZipStore&) = delete;
  ZipStore& operator=(const ZipStore&) = delete;

  void put(const std::string& key, std::span<const std::uint8_t> value) override {
    if (key.size() > 0xFFFF) throw ConfigError(key + ": zip entry name too long");
    if (names_.contains(key)) {
      // A zip cannot take a key back; the writer only ever puts each key once.
      throw FormatError(final_path_.string() + ": zip entry " + key + " written twice");
    }
    Entry e{key, crc32_of(value), value.size(), offset_bytes_};
    const bool big = e.size_bytes >= kMax32;
    Bytes h;
    h.u32(0x04034b50).u16(big ? 45 : 20).u16(0).u16(0).u16(kDosTime).u16(kDosDate).u32(e.crc32);
    h.u32(big ? kMax32 : e.size_bytes).u32(big ? kMax32 : e.size_bytes);
    h.u16(key.size()).u16(big ? 20 : 0).text(key);
    if (big) h.u16(0x0001).u16(16).u64(e.size_bytes).u64(e.size_bytes);
    append(h.data().data(), h.data().size());
    append(value.data(), value.size());
    names_.insert(key);
    entries_.push_back(std::move(e));
  }

  void finish() override {
    const std::uint64_t cd_offset = offset_bytes_;
    for (const auto& e : entries_) {
      const bool big_size = e.size_bytes >= kMax32;
      const bool big_offset = e.offset_bytes >= kMax32;
      Bytes extra;
      if (big_size) extra.u64(e.size_bytes).u64(e.size_bytes);
      if (big_offset) extra.u64(e.offset_bytes);
      const bool zip64 = big_size || big_offset;
      Bytes h;
      h.u32(0x02014b50).u16(0x0300 | 45).u16(zip64 ? 45 : 20).u16(0).u16(0);
      h.u16(kDosTime).u16(kDosDate).u32(e.crc32);
      h.u32(big_size ? kMax32 : e.size_bytes).u32(big_size ? kMax32 : e.size_bytes);
      h.u16(e.name.size()).u16(zip64 ? extra.data().size() + 4 : 0).u16(0).u16(0).u16(0);
      h.u32(std::uint64_t{0100644} << 16).u32(big_offset ? kMax32 : e.offset_bytes).text(e.name);
      if (zip64) h.u16(0x0001).u16(extra.data().size()).bytes(extra.data());
      append(h.data().data(), h.data().size());
    }
    const std::uint64_t cd_size = offset_bytes_ - cd_offset;
    const std::uint64_t count = entries_.size();
    const bool zip64 = count >= 0xFFFF || cd_offset >= kMax32 || cd_size >= kMax32;
    Bytes end;
    if (zip64) {
      const std::uint64_t record_offset = offset_bytes_;
      end.u32(0x06064b50).u64(44).u16(0x0300 | 45).u16(45).u32(0).u32(0);
      end.u64(count).u64(count).u64(cd_size).u64(cd_offset);
      end.u32(0x07064b50).u32(0).u64(record_offset).u32(1);
    }
    end.u32(0x06054b50).u16(0).u16(0);
    end.u16(zip64 ? 0xFFFF : count).u16(zip64 ? 0xFFFF : count);
    end.u32(zip64 ? kMax32 : cd_size).u32(zip64 ? kMax32 : cd_offset).u16(0);
    append(end.data().data(), end.data().size());
    if (::fsync(fd_) != 0) throw IoError(tmp_path_.string() + ": fsync failed: " + errno_text());
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) throw IoError(tmp_path_.string() + ": close failed: " + errno_text());
    durable_rename(tmp_path_, final_path_);
  }

  void abandon() override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    ::unlink(tmp_path_.c_str());
  }

 private:
  struct Entry {
    std::string name;
    std::uint32_t crc32;
    std::uint64_t size_bytes;
    std::uint64_t offset_bytes;
  };
  static constexpr std::uint64_t kMax32 = 0xFFFFFFFFU;
  static constexpr std::uint64_t kDosTime = 0;
  static constexpr std::uint64_t kDosDate = (0 << 9) | (1 << 5) | 1;  // 1980-01-01

  void append(const std::uint8_t* data, std::size_t size) {
    write_all(fd_, data, size, tmp_path_.string());
    offset_bytes_ += size;
  }

  fs::path final_path_;
  fs::path tmp_path_;
  int fd_ = -1;
  std::uint64_t offset_bytes_ = 0;
  std::vector<Entry> entries_;
  std::set<std::string> names_;
};

// ---------------------------------------------------------------- arrays

// What an existing data/<key>/.zarray says, for Append.
struct ExistingArray {
  json zarray;  // kept whole, so fields this writer does not set survive the rewrite
  ZarrDtype dtype = ZarrDtype::UInt8;
  std::vector<std::uint64_t> shape;
  std::uint64_t rows_per_chunk = 0;
  ZarrCompressor compressor;
  char separator = '.';
};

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

void check_key(const std::string& key) {
  const bool ok =
      !key.empty() && key.front() != '.' && std::all_of(key.begin(), key.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!ok) throw ConfigError("zarr array key '" + key + "': use letters, digits, '_', '-' or '.'");
}

json parse_json_file(const fs::path& path) {
  try {
    return json::parse(read_small_file(path));
  } catch (const json::exception& e) {
    throw FormatError(path.string() + ": not valid JSON: " + e.what());
  }
}

// Reads one .zarray the way this writer can continue it: C order, no filters,
// chunked along the first dimension only.
ExistingArray read_existing_array(const fs::path& zarray_path, const std::string& name) {
  ExistingArray a;
  a.zarray = parse_json_file(zarray_path);
  const auto bad = [&](const std::string& why) {
    return FormatError(zarray_path.string() + ": " + name + ": " + why);
  };
  try {
    if (a.zarray.at("zarr_format").get<int>() != 2) throw bad("not zarr_format 2");
    const auto dtype = parse_dtype(a.zarray.at("dtype").get<std::string>());
    if (!dtype) throw bad("dtype " + a.zarray.at("dtype").dump() + " is not supported");
    a.dtype = *dtype;
    a.shape = a.zarray.at("shape").get<std::vector<std::uint64_t>>();
    const auto chunks = a.zarray.at("chunks").get<std::vector<std::uint64_t>>();
    if (a.shape.empty() || chunks.size() != a.shape.size() || chunks[0] == 0) {
      throw bad("shape " + shape_text(a.shape) + " / chunks " + shape_text(chunks) +
                " is not a step-major array");
    }
    if (!std::equal(chunks.begin() + 1, chunks.end(), a.shape.begin() + 1)) {
      throw bad("chunks " + shape_text(chunks) + " split more than the step dimension");
    }
    a.rows_per_chunk = chunks[0];
    if (a.zarray.value("order", "C") != "C") throw bad("order is not C");
    if (a.zarray.contains("filters") && !a.zarray.at("filters").is_null()) {
      throw bad("filters are not supported");
    }
    const auto& c = a.zarray.at("compressor");
    if (c.is_null()) {
      a.compressor = ZarrCompressor::none();
    } else if (c.at("id").get<std::string>() == "zstd" && !c.value("checksum", false)) {
      a.compressor = ZarrCompressor::zstd(c.at("level").get<int>());
    } else {
      throw bad("compressor " + c.dump() + " is not supported (only zstd or none)");
    }
    const std::string sep = a.zarray.value("dimension_separator", ".");
    if (sep != "." && sep != "/") throw bad("dimension_separator '" + sep + "'");
    a.separator = sep[0];
  } catch (const json::exception& e) {
    throw bad(std::string("malformed metadata: ") + e.what());
  }
  return a;
}

std::vector<std::uint8_t> read_chunk(const fs::path& path, const ZarrCompressor& compressor,
                                     std::size_t expected_bytes) {
  const std::string text = read_small_file(path);
  std::vector<std::uint8_t> raw(text.begin(), text.end());
  if (compressor.kind == ZarrCompressor::Kind::Zstd) raw = zstd_decompress(raw, path.string());
  if (raw.size() != expected_bytes) {
    throw FormatError(path.string() + ": chunk holds " + std::to_string(raw.size()) +
                      " bytes, expected " + std::to_string(expected_bytes));
  }
  return raw;
}

}  // namespace

std::string_view zarr_dtype_string(ZarrDtype dtype) {
  switch (dtype) {
    case ZarrDtype::UInt8:
      return "|u1";
    case ZarrDtype::Int32:
      return "<i4";
    case ZarrDtype::Int64:
      return "<i8";
    case ZarrDtype::Float32:
      return "<f4";
    case ZarrDtype::Float64:
      return "<f8";
  }
  return "?";
}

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

  json new_zarray(const ArrayState& a) const {
    std::vector<std::uint64_t> shape{total_steps};
    std::vector<std::uint64_t> chunks{a.spec.rows_per_chunk};
    shape.insert(shape.end(), a.spec.row_shape.begin(), a.spec.row_shape.end());
    chunks.insert(chunks.end(), a.spec.row_shape.begin(), a.spec.row_shape.end());
    return {{"zarr_format", 2},
            {"shape", shape},
            {"chunks", chunks},
            {"dtype", zarr_dtype_string(a.spec.dtype)},
            {"compressor", compressor_json(a.spec.compressor)},
            {"fill_value", is_float(a.spec.dtype) ? json(0.0) : json(0)},
            {"order", "C"},
            {"filters", nullptr},
            {"dimension_separator", "."}};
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
      json zarray = a.existing_zarray ? *a.existing_zarray : new_zarray(a);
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
    put_json("meta/episode_ends/.zarray",
             {{"zarr_format", 2},
              {"shape", json::array({count})},
              {"chunks", json::array({std::max<std::uint64_t>(count, 1)})},
              {"dtype", "<i8"},
              {"compressor", nullptr},
              {"fill_value", 0},
              {"order", "C"},
              {"filters", nullptr},
              {"dimension_separator", "."}});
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
    impl_->store = std::make_unique<ZipStore>(root);
    return;
  }
  if (options.mode == ZarrOpenMode::Append && exists) {
    try {
      impl_->load_existing();
    } catch (const fs::filesystem_error& e) {
      throw IoError(root.string() + ": cannot read the existing dataset: " + e.what());
    }
    impl_->store = std::make_unique<DirectoryStore>(root, false);
    return;
  }
  if (exists)
    throw ConfigError(root.string() + ": already exists; remove it or open it in Append mode");
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw IoError(root.string() + ": cannot create: " + ec.message());
  impl_->store = std::make_unique<DirectoryStore>(root, true);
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
      std::string chunk_name = std::to_string(index);
      for (std::size_t i = 0; i < spec.row_shape.size(); ++i)
        chunk_name += std::string(1, a.separator) + "0";
      const auto raw =
          read_chunk(m.root / "data" / spec.key / chunk_name, spec.compressor, a.chunk.size());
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
