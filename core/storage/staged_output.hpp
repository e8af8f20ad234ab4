#pragma once
// A long job's output (a dataset export) is written into a staging folder beside its final
// name and renamed into place only when it is whole, so a crash, a Ctrl-C or a full disk never
// leaves a half dataset under the final name. The staging folder is removed when the job is
// abandoned (destroyed without commit); one left behind by a crash is named so a user can tell
// it apart (`<name>.partial-<pid>`) and `remove_stale_partials` clears it.
#include <filesystem>
#include <string>
#include <vector>

namespace seedumi {

class StagedOutput {
 public:
  // ConfigError when `final_path` exists already or its parent folder does not; IoError when the
  // staging folder cannot be made.
  explicit StagedOutput(std::filesystem::path final_path);
  ~StagedOutput();  // removes the staging folder unless committed
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Where the job writes.
  const std::filesystem::path& staging_path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Renames the staging folder to the final name (durably). IoError when the rename fails; the
  // staging folder is then left for the caller's error message and removed on destruction.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Staging folders of `final_path` whose writing process no longer runs; removes them and
// returns what it removed.
std::vector<std::filesystem::path> remove_stale_partials(const std::filesystem::path& final_path);

}  // namespace seedumi
