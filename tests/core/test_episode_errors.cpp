// Failures at the edges: unwritable places, a full disk, bad arguments, and a
// writer used wrongly. Each must be a clean exception naming the file.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>

#include "core/episode/episode_recovery.hpp"
#include "core/errors.hpp"
#include "tests/core/test_episode_support.hpp"

namespace seedumi {
namespace {

using test::TempDir;

std::vector<StreamSchema> two_streams() {
  return {schema_for(StreamKind::HumanEncoders), schema_for(StreamKind::Events)};
}

void expect_create_fails(const std::filesystem::path& file, const std::string& needle) {
  try {
    EpisodeFileWriter writer(file, test::test_header(), two_streams());
    ADD_FAILURE() << "created " << file;
  } catch (const IoError& e) {
    const std::string message = e.what();
    EXPECT_TRUE(test::starts_with(message, file.string() + ": cannot create the episode file"))
        << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

TEST(EpisodeWriterErrors, UnwritablePlacesGiveIoError) {
  TempDir dir;
  expect_create_fails(dir / "no_such_folder" / "e.h5", "No such file or directory");
  std::ofstream(dir / "plain_file") << "x";
  expect_create_fails(dir / "plain_file" / "e.h5", "Not a directory");
  // Even root cannot create files in sysfs.
  expect_create_fails("/sys/seedumi-episode-test.h5", "errno");
  if (::geteuid() != 0) {
    const auto locked = dir / "locked";
    std::filesystem::create_directory(locked);
    std::filesystem::permissions(
        locked, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    expect_create_fails(locked / "e.h5", "Permission denied");
  }
}

TEST(EpisodeWriterErrors, NeverOverwritesAnExistingFile) {
  TempDir dir;
  const auto file = dir / "taken.h5";
  std::ofstream(file) << "precious";
  expect_create_fails(file, "");
  EXPECT_EQ(test::read_file_bytes(file),
            (std::vector<char>{'p', 'r', 'e', 'c', 'i', 'o', 'u', 's'}));
}

// Exit codes of the full-disk child.
enum FullDiskResult : int {
  kCleanIoError = 0,
  kNeverFailed = 3,
  kBadMessage = 4,
  kOtherException = 5,
  kNotStopped = 6,
};

enum class FailurePoint { Create = 0, Flush, Close };

void limit_file_size(rlim_t bytes) {
  const rlimit limit{bytes, bytes};
  ::setrlimit(RLIMIT_FSIZE, &limit);
}

// In a child limited by RLIMIT_FSIZE (SIGXFSZ ignored, so writes fail with
// EFBIG as on a full disk): writes until the writer fails at `point`. It ends
// with std::exit and the failed writer still alive, so HDF5's exit handler
// runs over whatever the writer left open.
[[noreturn]] void fill_disk(const std::filesystem::path& file, FailurePoint point, int report_fd) {
  ::signal(SIGXFSZ, SIG_IGN);
  if (point == FailurePoint::Create) limit_file_size(2048);
  if (point == FailurePoint::Flush) limit_file_size(300 * 1024);
  int code = kNeverFailed;
  std::optional<EpisodeFileWriter> writer;
  try {
    writer.emplace(file, test::test_header(), two_streams());
    test::append_generated(*writer, 0, StreamKind::HumanEncoders, 0, 100);
    writer->flush();
    std::uint64_t flushed = 100;
    if (::write(report_fd, &flushed, sizeof flushed) != sizeof flushed) std::exit(7);
    if (point == FailurePoint::Close) {
      // Rows that fit the chunk cache, then no room left for close() to write them.
      limit_file_size(std::filesystem::file_size(file) + 512);
      test::append_generated(*writer, 0, StreamKind::HumanEncoders, flushed, 2000);
      writer->close(EpisodeFooter{});
    }
    for (std::uint64_t row = flushed; row < 1'000'000; row += 100) {
      test::append_generated(*writer, 0, StreamKind::HumanEncoders, row, 100);
      writer->flush();
      flushed = row + 100;
      if (::write(report_fd, &flushed, sizeof flushed) != sizeof flushed) std::exit(7);
    }
  } catch (const IoError& e) {
    const std::string message = e.what();
    std::fprintf(stderr, "full disk child: %s\n", message.c_str());
    const bool good = test::starts_with(message, file.string() + ": ") &&
                      (message.find("File too large") != std::string::npos ||
                       message.find("errno = 27") != std::string::npos);
    code = good ? kCleanIoError : kBadMessage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "full disk child: unexpected %s\n", e.what());
    code = kOtherException;
  }
  if (code == kCleanIoError && writer) {
    // A failed writer refuses further work instead of half-writing.
    try {
      writer->flush();
      code = kNotStopped;
    } catch (const IoError& e) {
      if (std::string(e.what()).find("earlier error") == std::string::npos) code = kNotStopped;
    }
  }
  std::exit(code);
}

int run_fill_disk(const std::filesystem::path& file, FailurePoint point, std::uint64_t& flushed) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    fill_disk(file, point, fds[1]);
  }
  ::close(fds[1]);
  flushed = 0;
  std::uint64_t value = 0;
  while (::read(fds[0], &value, sizeof value) == sizeof value) flushed = value;
  ::close(fds[0]);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "full-disk child crashed: status " << status;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(EpisodeWriterErrors, FullDiskGivesIoErrorAndKeepsFlushedRowsRecoverable) {
  TempDir dir;
  for (const FailurePoint point : {FailurePoint::Flush, FailurePoint::Close}) {
    const std::string label = point == FailurePoint::Flush ? "flush" : "close";
    SCOPED_TRACE("failing in " + label);
    const auto file = dir / (label + ".h5");
    std::uint64_t flushed = 0;
    ASSERT_EQ(run_fill_disk(file, point, flushed), kCleanIoError);
    EXPECT_GT(flushed, 0u);
    const auto recovered = dir / (label + ".recovered.h5");
    const auto result = recover_episode_file(file, recovered);
    EXPECT_GE(result.streams[0].rows_recovered, flushed);
    const auto reader = EpisodeReader::open(recovered);
    const auto rows = reader.read_encoders("human_encoders", 0, reader.streams()[0].rows);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].angle_rad, test::encoder_sample(i).angle_rad) << "row " << i;
    }
  }
}

TEST(EpisodeWriterErrors, DiskFullAtCreationLeavesNoFile) {
  TempDir dir;
  const auto file = dir / "tiny.h5";
  std::uint64_t flushed = 0;
  EXPECT_EQ(run_fill_disk(file, FailurePoint::Create, flushed), kCleanIoError);
  EXPECT_EQ(flushed, 0u);
  EXPECT_FALSE(std::filesystem::exists(file));
}

// A real ENOSPC: a 256 KiB tmpfs in a private mount namespace of a child
// (needs CAP_SYS_ADMIN; skipped without it). The child also recovers the
// full file to a folder outside the small filesystem.
TEST(EpisodeWriterErrors, NoSpaceLeftOnDeviceGivesIoError) {
  TempDir dir;
  const auto small = dir / "small";
  std::filesystem::create_directory(small);
  const auto file = small / "full.h5";
  const auto recovered = dir / "recovered.h5";
  constexpr int kCannotMount = 20;
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    if (::unshare(CLONE_NEWNS) != 0 ||
        ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("none", small.c_str(), "tmpfs", 0, "size=256k") != 0) {
      ::_exit(kCannotMount);
    }
    int code = kNeverFailed;
    std::optional<EpisodeFileWriter> writer;
    std::uint64_t flushed = 0;
    try {
      writer.emplace(file, test::test_header(), two_streams());
      for (std::uint64_t row = 0; row < 1'000'000; row += 100) {
        test::append_generated(*writer, 0, StreamKind::HumanEncoders, row, 100);
        writer->flush();
        flushed = row + 100;
      }
    } catch (const IoError& e) {
      std::fprintf(stderr, "no-space child: %s\n", e.what());
      const std::string message = e.what();
      code = test::starts_with(message, file.string() + ": ") &&
                     message.find("No space left on device") != std::string::npos
                 ? kCleanIoError
                 : kBadMessage;
    }
    if (code == kCleanIoError) {
      try {
        recover_episode_file(file, recovered);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "no-space child: recovery failed: %s\n", e.what());
        code = kOtherException;
      }
    }
    if (::write(fds[1], &flushed, sizeof flushed) != sizeof flushed) code = 7;
    std::exit(code);  // with the failed writer alive: HDF5's exit handler runs
  }
  ::close(fds[1]);
  std::uint64_t flushed = 0;
  const bool reported = ::read(fds[0], &flushed, sizeof flushed) == sizeof flushed;
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "no-space child crashed: status " << status;
  if (WEXITSTATUS(status) == kCannotMount) GTEST_SKIP() << "cannot mount a small tmpfs here";
  ASSERT_EQ(WEXITSTATUS(status), kCleanIoError);
  ASSERT_TRUE(reported);
  EXPECT_GT(flushed, 0u);
  const auto reader = EpisodeReader::open(recovered);
  EXPECT_GE(reader.stream("human_encoders").rows, flushed);
  const auto rows = reader.read_encoders("human_encoders", 0, reader.stream("human_encoders").rows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].angle_rad, test::encoder_sample(i).angle_rad) << "row " << i;
  }
}

TEST(EpisodeWriterErrors, InvalidSchemasAndHeadersGiveConfigError) {
  TempDir dir;
  const auto file = dir / "e.h5";
  const auto header = test::test_header();
  EXPECT_THROW(EpisodeFileWriter(file, header, {}), ConfigError);
  EXPECT_THROW(EpisodeFileWriter(file, header,
                                 {schema_for(StreamKind::Events), schema_for(StreamKind::Events)}),
               ConfigError);
  StreamSchema no_time = schema_for(StreamKind::Events);
  no_time.columns.erase(no_time.columns.begin() + 1);
  EXPECT_THROW(EpisodeFileWriter(file, header, {no_time}), ConfigError);
  StreamSchema bad_name = schema_for(StreamKind::Events);
  bad_name.name = "a/b";
  EXPECT_THROW(EpisodeFileWriter(file, header, {bad_name}), ConfigError);
  StreamSchema no_chunk = schema_for(StreamKind::Events);
  no_chunk.chunk_rows = 0;
  EXPECT_THROW(EpisodeFileWriter(file, header, {no_chunk}), ConfigError);
  StreamSchema twice = schema_for(StreamKind::Events);
  twice.columns.push_back(twice.columns.back());
  EXPECT_THROW(EpisodeFileWriter(file, header, {twice}), ConfigError);
  auto bad_extra = header;
  bad_extra.extra[""] = "x";
  EXPECT_THROW(EpisodeFileWriter(file, bad_extra, two_streams()), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(file));
}

TEST(EpisodeWriterErrors, MisuseGivesConfigError) {
  TempDir dir;
  const auto file = dir / "e.h5";
  EpisodeFileWriter writer(file, test::test_header(), two_streams());
  ColumnBatch wrong(writer.streams()[1]);
  append_row(wrong, test::event_sample(0));
  EXPECT_THROW(writer.append(0, wrong), ConfigError);  // events batch into encoders
  EXPECT_THROW(writer.append(2, wrong), ConfigError);  // no such stream
  ColumnBatch partial(writer.streams()[0]);
  const TimeNs t = 5;
  partial.put(0, &t, sizeof t);
  partial.end_row();  // a row with one column set
  EXPECT_THROW(writer.append(0, partial), ConfigError);
  writer.append(1, wrong);
  EpisodeFooter unknown;
  unknown.streams.push_back(StreamCounters{"nope", 1, 1, 0});
  EXPECT_THROW(writer.close(unknown), ConfigError);
  EXPECT_FALSE(writer.is_closed());
  writer.close(EpisodeFooter{});
  EXPECT_TRUE(writer.is_closed());
  EXPECT_THROW(writer.append(1, wrong), ConfigError);
  EXPECT_THROW(writer.flush(), ConfigError);
  EXPECT_THROW(writer.close(EpisodeFooter{}), ConfigError);
  const auto reader = EpisodeReader::open(file);
  EXPECT_EQ(reader.stream("events").rows, 1u);
  EXPECT_EQ(reader.stream("human_encoders").rows, 0u);
  EXPECT_EQ(reader.stream("human_encoders").first_t_host_ns, 0);
}

TEST(EpisodeWriterErrors, DestroyedWithoutCloseKeepsAppendedRows) {
  TempDir dir;
  const auto file = dir / "abandoned.h5";
  {
    EpisodeFileWriter writer(file, test::test_header(), two_streams());
    test::append_generated(writer, 0, StreamKind::HumanEncoders, 0, 1500);
  }
  const auto reader = EpisodeReader::open(file);
  EXPECT_EQ(reader.header().status, kStatusRecording);
  EXPECT_FALSE(reader.header().footer.has_value());
  EXPECT_EQ(reader.stream("human_encoders").rows, 1500u);
}

TEST(EpisodeReaderErrors, MissingAndUnreadableFilesGiveIoError) {
  TempDir dir;
  try {
    EpisodeReader::open(dir / "missing.h5");
    FAIL() << "missing file opened";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "missing.h5").string() + ": no such file");
  }
  try {
    EpisodeReader::open(dir.path(), ReadMode::Swmr);
    FAIL() << "folder opened";
  } catch (const IoError& e) {
    EXPECT_TRUE(test::starts_with(e.what(), dir.path().string() + ": is a folder")) << e.what();
  }
  if (::geteuid() != 0) {
    const auto file = dir / "secret.h5";
    test::write_standard_episode(file, 64);
    std::filesystem::permissions(file, std::filesystem::perms::none);
    try {
      EpisodeReader::open(file);
      FAIL() << "unreadable file opened";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("Permission denied"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace seedumi
