#include "core/storage/staged_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi {
namespace {

constexpr const char* kPartialMarker = ".partial-";

std::filesystem::path partial_name(const std::filesystem::path& final_path, long pid) {
  return final_path.parent_path() /
         (final_path.filename().string() + kPartialMarker + std::to_string(pid));
}

bool process_alive(long pid) {
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// `to` becomes a copy of `from` whose files are hard links to the originals (byte copies where a
// link cannot be made); symbolic links are copied as links.
void link_tree(const std::filesystem::path& from, const std::filesystem::path& to) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const fs::path target = to / it->path().lexically_relative(from);
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    if (fs::is_directory(status)) {
      fs::create_directory(target, ec);
    } else if (fs::is_symlink(status)) {
      fs::copy_symlink(it->path(), target, ec);
    } else if (fs::is_regular_file(status)) {
      fs::create_hard_link(it->path(), target, ec);
      if (ec) {
        ec.clear();
        fs::copy_file(it->path(), target, ec);
      }
    }
    if (ec)
      throw IoError("cannot stage a copy of " + it->path().string() + " at " + target.string() +
                    ": " + ec.message());
  }
  if (ec) throw IoError("cannot read " + from.string() + " to stage a copy: " + ec.message());
}

}  // namespace

StagedOutput::StagedOutput(std::filesystem::path final_path, StagingStart start)
    : final_(std::move(final_path)), start_(start) {
  std::error_code ec;
  if (final_.filename().empty())
    throw ConfigError("output path '" + final_.string() + "' names no folder");
  const std::filesystem::path parent =
      final_.parent_path().empty() ? std::filesystem::path(".") : final_.parent_path();
  if (!std::filesystem::is_directory(parent, ec))
    throw ConfigError("output folder " + parent.string() + " does not exist");
  if (start_ == StagingStart::Empty && std::filesystem::exists(final_, ec))
    throw ConfigError(final_.string() + " exists already; choose a new name or append to it");
  if (start_ == StagingStart::CopyOfExisting && !std::filesystem::is_directory(final_, ec))
    throw ConfigError(final_.string() + " is not an existing folder to update");
  remove_stale_partials(final_);
  staging_ = partial_name(final_, static_cast<long>(::getpid()));
  std::filesystem::remove_all(staging_, ec);  // our own pid's leftover from an earlier job
  if (!std::filesystem::create_directories(staging_, ec) || ec)
    throw IoError("cannot create the staging folder " + staging_.string() + ": " +
                  (ec ? ec.message() : std::string("unknown error")));
  if (start_ == StagingStart::CopyOfExisting) {
    try {
      link_tree(final_, staging_);
    } catch (...) {
      std::filesystem::remove_all(staging_, ec);
      throw;
    }
  }
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

void StagedOutput::commit() {
  if (committed_) return;
  std::error_code ec;
  if (start_ == StagingStart::CopyOfExisting) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      throw IoError("cannot swap " + staging_.string() + " with " + final_.string() +
                    " atomically: " + std::strerror(errno) + "; " + final_.string() +
                    " is unchanged");
    committed_ = true;
    const std::filesystem::path parent =
        final_.parent_path().empty() ? std::filesystem::path(".") : final_.parent_path();
    fsync_path(parent);
    std::filesystem::remove_all(staging_, ec);  // the old tree; a leftover is a stale partial
    return;
  }
  if (std::filesystem::exists(final_, ec))
    throw IoError(final_.string() + " appeared while the output was written; the result stays in " +
                  staging_.string());
  durable_rename(staging_, final_);
  committed_ = true;
}

std::vector<std::filesystem::path> remove_stale_partials(const std::filesystem::path& final_path) {
  std::vector<std::filesystem::path> removed;
  const std::filesystem::path parent =
      final_path.parent_path().empty() ? std::filesystem::path(".") : final_path.parent_path();
  const std::string prefix = final_path.filename().string() + kPartialMarker;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    if (pid_text.empty() || *end != '\0' || pid <= 0) continue;
    if (pid == static_cast<long>(::getpid()) || process_alive(pid)) continue;
    std::error_code rm;
    std::filesystem::remove_all(e.path(), rm);
    if (!rm) removed.push_back(e.path());
  }
  return removed;
}

}  // namespace seedumi
