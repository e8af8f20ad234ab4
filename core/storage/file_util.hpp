#pragma once
// Small POSIX helpers for crash-safe file handling.
#include <cstdint>
#include <filesystem>
#include <string>

namespace seedumi {

// Writes `content` to `path` atomically: temp file, fsync, rename, fsync of the folder.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);
std::string read_small_file(const std::filesystem::path& path);  // IoError if unreadable
void fsync_path(const std::filesystem::path& path);              // file or folder
// Renames a folder and makes the rename durable (fsync of both parents).
void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to);

struct FileDigest {
  std::uint64_t bytes = 0;
  std::uint32_t crc32 = 0;
};
FileDigest digest_file(const std::filesystem::path& path);

// An exclusive advisory lock (flock) held for the object's lifetime. The kernel
// drops it when the process dies, even by SIGKILL: a staged episode whose lock
// can be taken belongs to nobody alive.
class FileLock {
 public:
  enum class Mode { Wait = 0, TryOnly };
  FileLock() = default;
  static FileLock acquire(const std::filesystem::path& path, Mode mode);  // TryOnly: may be !held()
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  bool held() const { return fd_ >= 0; }
  void release();

 private:
  int fd_ = -1;
};

}  // namespace seedumi
