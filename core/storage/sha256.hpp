#pragma once
// SHA-256 (FIPS 180-4), for provenance: a dataset's manifest names the mapping it was made
// with by a hash of that mapping's files, so a retrained model under the same folder name is
// told apart. Streaming: feed any number of chunks, then take the digest once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace seedumi {

class Sha256 {
 public:
  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  void update(std::string_view text);
  // The 32-byte digest; the object is spent afterwards (ConfigError on a second call).
  std::array<std::uint8_t, 32> digest();
  // The digest as 64 lowercase hex digits.
  std::string hex_digest();

 private:
  void compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool finished_ = false;
};

// The hex SHA-256 of one file's bytes. IoError naming the file when it cannot be read.
std::string sha256_of_file(const std::filesystem::path& file);

// One hash over a folder's regular files, in name order: each file contributes its relative
// path, a NUL, its size and its bytes, so a rename or a moved byte changes the hash. IoError
// naming the folder or file.
std::string sha256_of_folder(const std::filesystem::path& folder);

}  // namespace seedumi
