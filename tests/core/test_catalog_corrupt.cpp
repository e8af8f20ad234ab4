// Catalog: damaged, foreign, newer and unreachable files are reported with the
// file's name and left exactly as they were; nothing crashes.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include "tests/core/temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

using seedumi::test::TempDir;

constexpr TimeNs kT0 = 1'797'051'012'123'000'000;
constexpr std::size_t kPageBytes = 4096;  // SQLite's default page size

std::vector<char> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& file, const std::vector<char>& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A catalog with enough rows to span many pages, closed so the WAL is folded in.
std::vector<char> real_catalog_bytes(const fs::path& folder) {
  const fs::path file = folder / "source.sqlite";
  {
    Catalog c(file);
    for (int i = 0; i < 300; ++i) {
      EpisodeRecord e;
      e.uid = make_episode_uid(kT0 + i * kNsPerSecond, static_cast<std::uint32_t>(i));
      e.kind = EpisodeKind::HumanDemo;
      e.task = "airpods_insertion";
      e.object = "marker_pen";
      e.operator_name = "operator-" + std::to_string(i % 4);
      e.started_ns = kT0 + i * kNsPerSecond;
      e.notes = std::string(200, static_cast<char>('a' + i % 26));
      c.begin_episode(e);
      c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + kNsPerSecond,
                       "sessions/s/" + e.uid);
    }
  }
  auto bytes = read_bytes(file);
  fs::remove(file);
  return bytes;
}

void fill_garbage(std::vector<char>& bytes, std::size_t begin, std::size_t count,
                  std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = begin; i < begin + count && i < bytes.size(); ++i) {
    bytes[i] = static_cast<char>(byte(rng));
  }
}

// Opening must throw FormatError naming the file, and leave the file untouched.
void expect_format_error(const fs::path& file, const std::string& expected_words) {
  const auto before = read_bytes(file);
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      Catalog c(file);
      ADD_FAILURE() << "opened " << file << " without error";
    } catch (const FormatError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(expected_words), std::string::npos) << msg;
    }
  }
  EXPECT_EQ(read_bytes(file), before) << "the catalog file was modified";
}

void raw_exec(const fs::path& file, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

template <typename Fn>
std::string io_error_message(Fn&& fn) {
  try {
    fn();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected IoError";
  return {};
}

}  // namespace

TEST(CatalogCorrupt, TheUndamagedCopyOpens) {
  // Guards the tests below: their damage, not the copy, is what fails.
  TempDir dir;
  const auto bytes = real_catalog_bytes(dir.path());
  ASSERT_GT(bytes.size(), 20 * kPageBytes);
  write_bytes(dir.path() / "catalog.sqlite", bytes);
  Catalog c(dir.path() / "catalog.sqlite");
  EXPECT_EQ(c.count_episodes(), 300u);
}

TEST(CatalogCorrupt, GarbageOverTheHeader) {
  TempDir dir;
  auto bytes = real_catalog_bytes(dir.path());
  std::mt19937 rng(1);
  fill_garbage(bytes, 0, 100, rng);
  const fs::path file = dir.path() / "catalog.sqlite";
  write_bytes(file, bytes);
  expect_format_error(file, "not a SQLite database");
}

TEST(CatalogCorrupt, GarbageOverRandomPages) {
  TempDir dir;
  const auto clean = real_catalog_bytes(dir.path());
  const std::size_t pages = clean.size() / kPageBytes;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    auto bytes = clean;
    std::uniform_int_distribution<std::size_t> page(1, pages - 1);  // page 1 keeps the header
    for (int k = 0; k < 3; ++k) fill_garbage(bytes, page(rng) * kPageBytes, kPageBytes, rng);
    const fs::path file = dir.path() / ("catalog-" + std::to_string(trial) + ".sqlite");
    write_bytes(file, bytes);
    expect_format_error(file, "corrupt");
  }
}

TEST(CatalogCorrupt, GarbageInsideTheSchemaPage) {
  TempDir dir;
  auto bytes = real_catalog_bytes(dir.path());
  std::mt19937 rng(3);
  fill_garbage(bytes, 100, kPageBytes - 100, rng);  // page 1 after the file header
  const fs::path file = dir.path() / "catalog.sqlite";
  write_bytes(file, bytes);
  expect_format_error(file, "corrupt");
}

TEST(CatalogCorrupt, TruncatedFile) {
  TempDir dir;
  const auto clean = real_catalog_bytes(dir.path());
  for (const std::size_t keep : {clean.size() / 2, 3 * kPageBytes + 123, std::size_t{60}}) {
    const fs::path file = dir.path() / ("catalog-" + std::to_string(keep) + ".sqlite");
    write_bytes(file, std::vector<char>(clean.begin(), clean.begin() + keep));
    expect_format_error(file, "corrupt");
  }
}

TEST(CatalogCorrupt, TextFile) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  std::ofstream(file) << "uid,task\nep-1,screw_driving\n";
  expect_format_error(file, "not a SQLite database");
}

TEST(CatalogCorrupt, CatalogFromANewerVersion) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  { Catalog c(file); }
  raw_exec(file, "PRAGMA user_version = 99");
  expect_format_error(file, "schema version 99");
}

TEST(CatalogCorrupt, ForeignSqliteDatabaseIsNotTouched) {
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  raw_exec(file, "CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT)");
  expect_format_error(file, "refusing to modify it");
  const fs::path other = dir.path() / "other.sqlite";
  raw_exec(other, "CREATE TABLE t (x); PRAGMA user_version = 1");
  expect_format_error(other, "not a SEED-UMI catalog");
}

TEST(CatalogCorrupt, EmptyFileBecomesACatalog) {
  // Zero bytes hold no data to lose (e.g. touched by a script).
  TempDir dir;
  const fs::path file = dir.path() / "catalog.sqlite";
  std::ofstream{file};
  Catalog c(file);
  EXPECT_EQ(c.schema_version(), kCatalogSchemaVersion);
  EXPECT_EQ(c.tasks().size(), 5u);
}

TEST(CatalogCorrupt, UnreachableLocationsAreIoErrors) {
  TempDir dir;
  const fs::path missing = dir.path() / "no-such-folder" / "catalog.sqlite";
  auto msg = io_error_message([&] { Catalog c(missing); });
  EXPECT_NE(msg.find(missing.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(missing.parent_path()));

  std::ofstream(dir.path() / "plain-file") << "x";
  const fs::path under_file = dir.path() / "plain-file" / "catalog.sqlite";
  msg = io_error_message([&] { Catalog c(under_file); });
  EXPECT_NE(msg.find("is not a folder"), std::string::npos) << msg;

  fs::create_directory(dir.path() / "catalog.sqlite");
  msg = io_error_message([&] { Catalog c(dir.path() / "catalog.sqlite"); });
  EXPECT_NE(msg.find("not a regular file"), std::string::npos) << msg;
}

TEST(CatalogCorrupt, ReadOnlyFolderIsAnIoError) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores file permissions";
  TempDir dir;
  const fs::path folder = dir.path() / "locked";
  fs::create_directory(folder);
  { Catalog c(folder / "catalog.sqlite"); }
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  const auto msg = io_error_message([&] { Catalog c(folder / "catalog.sqlite"); });
  EXPECT_NE(msg.find("not writable"), std::string::npos) << msg;
  fs::permissions(folder, fs::perms::owner_all);
}
