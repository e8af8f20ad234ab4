// The zarr stores (core/export/zarr_store.hpp): a folder of files, or one zip.
#include "core/export/zarr_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <set>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi::zarr_detail {
namespace {

namespace fs = std::filesystem;

std::string errno_text() {
  return std::strerror(errno);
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

}  // namespace

std::unique_ptr<Store> make_directory_store(fs::path root, bool remove_on_abandon) {
  return std::make_unique<DirectoryStore>(std::move(root), remove_on_abandon);
}

std::unique_ptr<Store> make_zip_store(fs::path final_path) {
  return std::make_unique<ZipStore>(std::move(final_path));
}

}  // namespace seedumi::zarr_detail
