// A staged output appears under its final name only when committed: abandoned, nothing is left;
// an existing final name is refused; a crashed writer's staging folder is cleared by the next.
#include <gtest/gtest.h>

#include <fstream>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"
#include "core/storage/staged_output.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi {
namespace {

namespace fs = std::filesystem;

TEST(StagedOutput, CommitRenamesAndAbandonLeavesNothing) {
  test::TempDir dir;
  const fs::path out = dir.path() / "dataset";
  {
    StagedOutput staged(out);
    std::ofstream(staged.staging_path() / "meta.json") << "{}";
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(fs::exists(staged.staging_path() / "meta.json"));
    // Abandoned (an error, Ctrl-C): no half dataset under the final name, no staging left.
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir.path()));
  {
    StagedOutput staged(out);
    std::ofstream(staged.staging_path() / "meta.json") << "{}";
    staged.commit();
    EXPECT_TRUE(staged.committed());
  }
  EXPECT_TRUE(fs::exists(out / "meta.json"));
}

TEST(StagedOutput, RefusesAnExistingNameOrAMissingParent) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "taken");
  try {
    StagedOutput staged(dir.path() / "taken");
    FAIL() << "an existing output was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("exists already"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StagedOutput(dir.path() / "no" / "such" / "dataset"), ConfigError);
}

TEST(StagedOutput, ACrashedWritersStagingFolderIsCleared) {
  test::TempDir dir;
  const fs::path out = dir.path() / "dataset";
  // A pid that cannot be running (beyond pid_max) stands in for a writer that died.
  const fs::path stale = dir.path() / "dataset.partial-2147483640";
  fs::create_directories(stale);
  std::ofstream(stale / "half.parquet") << "x";
  const auto removed = remove_stale_partials(out);
  ASSERT_EQ(removed.size(), 1U);
  EXPECT_FALSE(fs::exists(stale));
}

// Appending: the staging folder starts as a linked copy; replacing a file there (a new file renamed
// over the name) and adding files leave the original as it was until commit() swaps the folders.
TEST(StagedOutput, CopyOfExistingLeavesTheOriginalUntilTheSwap) {
  test::TempDir dir;
  const fs::path out = dir.path() / "dataset";
  fs::create_directories(out / "data");
  write_file_atomically(out / "meta.json", "old");
  write_file_atomically(out / "data" / "file-000.bin", "frames");
  {
    StagedOutput staged(out, StagingStart::CopyOfExisting);
    EXPECT_EQ(read_small_file(staged.staging_path() / "data" / "file-000.bin"), "frames");
    write_file_atomically(staged.staging_path() / "meta.json", "new");
    write_file_atomically(staged.staging_path() / "data" / "file-001.bin", "more");
    // Abandoned: the original is untouched and no staging folder is left.
  }
  EXPECT_EQ(read_small_file(out / "meta.json"), "old");
  EXPECT_FALSE(fs::exists(out / "data" / "file-001.bin"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  {
    StagedOutput staged(out, StagingStart::CopyOfExisting);
    write_file_atomically(staged.staging_path() / "meta.json", "new");
    write_file_atomically(staged.staging_path() / "data" / "file-001.bin", "more");
    EXPECT_EQ(read_small_file(out / "meta.json"), "old");
    staged.commit();
    EXPECT_FALSE(fs::exists(staged.staging_path()));  // the old tree is gone
  }
  EXPECT_EQ(read_small_file(out / "meta.json"), "new");
  EXPECT_EQ(read_small_file(out / "data" / "file-000.bin"), "frames");
  EXPECT_EQ(read_small_file(out / "data" / "file-001.bin"), "more");
  EXPECT_THROW(StagedOutput(dir.path() / "missing", StagingStart::CopyOfExisting), ConfigError);
}

}  // namespace
}  // namespace seedumi
