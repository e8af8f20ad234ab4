// SHA-256 against the FIPS 180-4 / NIST example vectors, streaming in odd chunk sizes, and the
// folder hash's sensitivity to a renamed file or a changed byte.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "core/storage/sha256.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi {
namespace {

std::string hex_of(std::string_view text) {
  Sha256 h;
  h.update(text);
  return h.hex_digest();
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(hex_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a': crosses many blocks.
  EXPECT_EQ(hex_of(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, ChunkingDoesNotChangeTheDigest) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += static_cast<char>('a' + i % 26);
  const std::string whole = hex_of(text);
  for (const std::size_t chunk : {1U, 3U, 55U, 56U, 63U, 64U, 65U, 127U}) {
    Sha256 h;
    for (std::size_t i = 0; i < text.size(); i += chunk)
      h.update(std::string_view(text).substr(i, chunk));
    EXPECT_EQ(h.hex_digest(), whole) << "chunk " << chunk;
  }
}

TEST(Sha256, TheDigestIsTakenOnce) {
  Sha256 h;
  h.update("abc");
  (void)h.digest();
  EXPECT_THROW(h.update("more"), ConfigError);
  EXPECT_THROW((void)h.digest(), ConfigError);
}

TEST(Sha256, FolderHashSeesRenamesAndBytes) {
  test::TempDir dir;
  const auto folder = dir.path() / "mapping";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "model.pt") << "weights";
  std::ofstream(folder / "metadata.json") << "{}";
  const std::string first = sha256_of_folder(folder);
  EXPECT_EQ(sha256_of_folder(folder), first);
  EXPECT_EQ(sha256_of_file(folder / "model.pt"), hex_of("weights"));
  std::filesystem::rename(folder / "model.pt", folder / "model2.pt");
  EXPECT_NE(sha256_of_folder(folder), first);
  std::filesystem::rename(folder / "model2.pt", folder / "model.pt");
  EXPECT_EQ(sha256_of_folder(folder), first);
  std::ofstream(folder / "model.pt") << "weightz";
  EXPECT_NE(sha256_of_folder(folder), first);
  EXPECT_THROW(sha256_of_folder(dir.path() / "missing"), IoError);
  EXPECT_THROW(sha256_of_file(dir.path() / "missing.pt"), IoError);
}

}  // namespace
}  // namespace seedumi
