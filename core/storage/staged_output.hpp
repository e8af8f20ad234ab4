#pragma once
// A long job's output (a dataset export) is written into a staging folder beside its final
// name and renamed into place only when it is whole, so a crash, a Ctrl-C or a full disk never
// leaves a half dataset under the final name. The staging folder is removed when the job is
// abandoned (destroyed without commit); one left behind by a crash is named so a user can tell
// it apart (`<name>.partial-<pid>`) and `remove_stale_partials` clears it.
//
// Updating an existing folder (appending to a dataset) stages a copy of it: every file is
// hard-linked into the staging folder (copied where links fail), the job adds files and replaces
// others by writing a new file and renaming it over the old name (never by writing into one: that
// would change the original through the shared link), and commit() swaps the two folders in one
// rename (RENAME_EXCHANGE), then removes the old tree. A crash before the swap leaves the original
// untouched; one after it leaves the updated folder under the final name and the old tree under
// the staging name, for remove_stale_partials.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace seedumi {

enum class StagingStart : std::uint8_t {
  Empty = 1,       // a new output: the final path must not exist
  CopyOfExisting,  // an update: the final path must be a folder; staging starts as its copy
};

class StagedOutput {
 public:
  // Empty: ConfigError when `final_path` exists already or its parent folder does not.
  // CopyOfExisting: ConfigError when `final_path` is not a folder. IoError when the staging folder
  // cannot be made or filled.
  explicit StagedOutput(std::filesystem::path final_path, StagingStart start = StagingStart::Empty);
  ~StagedOutput();  // removes the staging folder unless committed
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Where the job writes.
  const std::filesystem::path& staging_path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Renames the staging folder to the final name (durably); for CopyOfExisting, swaps it with the
  // final folder atomically and removes the old tree. IoError when the rename fails (for
  // CopyOfExisting also on a file system without RENAME_EXCHANGE: the original stays as it was);
  // the staging folder is then left for the caller's error message and removed on destruction.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  StagingStart start_ = StagingStart::Empty;
  bool committed_ = false;
};

// Staging folders of `final_path` whose writing process no longer runs; removes them and
// returns what it removed.
std::vector<std::filesystem::path> remove_stale_partials(const std::filesystem::path& final_path);

}  // namespace seedumi
