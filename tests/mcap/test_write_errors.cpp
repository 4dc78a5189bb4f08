// Disk full and other write errors: the writer throws WriteError naming the file, and leaves a
// valid file holding every chunk completed before the error.

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>

#include <cerrno>
#include <csignal>
#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/writer.hpp>

#include "test_support.hpp"

namespace vigor::mcap::test {
namespace {

// Writes 4 KB messages until the writer throws; returns what the writer said and the number of
// messages written before the failing call.
struct Outcome {
  std::string message;
  int error_number = 0;
  std::uint64_t attempted = 0;
  std::uint64_t committed_by_stats = 0;
};

Outcome write_until_failure(const std::filesystem::path& path, std::uint64_t limit_messages) {
  WriterOptions options;
  options.chunk_size = 64 * 1024;
  options.compression = Compression::kNone;  // incompressible-sized: the disk fills predictably
  McapWriter writer(path, options);
  const auto channel = writer.add_channel("/camera/image", "cdr", 0);
  Outcome outcome;
  try {
    for (std::uint32_t i = 0; i < limit_messages; ++i) {
      std::vector<std::uint8_t> data(4096, static_cast<std::uint8_t>(i));
      std::memcpy(data.data(), &i, 4);
      writer.write(Message{channel, i, 1000u + i, 1000u + i, data});
      ++outcome.attempted;
    }
    writer.close();
  } catch (const WriteError& e) {
    outcome.message = e.what();
    outcome.error_number = e.error_number();
  }
  outcome.committed_by_stats = writer.stats().committed_message_count;
  EXPECT_FALSE(writer.is_open());
  EXPECT_THROW(writer.write(Message{channel, 0, 0, 0, {}}), WriteError);
  EXPECT_NO_THROW(writer.close());
  return outcome;
}

void expect_valid_prefix(const std::filesystem::path& path, const Outcome& outcome) {
  McapReader reader(path);
  EXPECT_TRUE(reader.indexed()) << "the writer should have managed to write its summary";
  EXPECT_FALSE(reader.truncated());
  EXPECT_TRUE(reader.verify().empty());
  const auto read = read_all(reader);
  EXPECT_GT(read.size(), 0u);
  EXPECT_EQ(read.size(), outcome.committed_by_stats);
  EXPECT_LT(read.size(), outcome.attempted + 1);
  for (std::uint32_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].sequence, i);
    std::uint32_t stamp = 0;
    std::memcpy(&stamp, read[i].data.data(), 4);
    ASSERT_EQ(stamp, i);
  }
  EXPECT_EQ(reader.statistics()->message_count, read.size());
}

TEST(WriteErrors, FileSizeLimitStopsCleanlyWithAValidFile) {
  // RLIMIT_FSIZE makes write() fail with EFBIG past the limit: a disk that fills at a known byte.
  ScratchDir dir;
  const auto path = dir / "limited.mcap";
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  struct sigaction previous {};
  ::sigaction(SIGXFSZ, &ignore, &previous);
  rlimit old_limit{};
  ::getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit limit = old_limit;
  limit.rlim_cur = 1'000'000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  const Outcome outcome = write_until_failure(path, 100'000);
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::sigaction(SIGXFSZ, &previous, nullptr);

  EXPECT_EQ(outcome.error_number, EFBIG) << outcome.message;
  EXPECT_NE(outcome.message.find(path.string()), std::string::npos) << outcome.message;
  EXPECT_NE(outcome.message.find("messages kept"), std::string::npos) << outcome.message;
  EXPECT_LE(std::filesystem::file_size(path), 1'000'000u);
  expect_valid_prefix(path, outcome);
}

TEST(WriteErrors, FullTmpfsGivesEnospcAndAValidFile) {
  ScratchDir dir;
  const auto mount_point = dir / "small_disk";
  std::filesystem::create_directories(mount_point);
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=2m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  }
  struct Unmount {  // also when an assertion returns early
    std::filesystem::path at;
    ~Unmount() { ::umount(at.c_str()); }
  } unmount{mount_point};
  const auto path = mount_point / "full.mcap";
  const Outcome outcome = write_until_failure(path, 100'000);
  EXPECT_EQ(outcome.error_number, ENOSPC) << outcome.message;
  EXPECT_NE(outcome.message.find("No space left on device"), std::string::npos) << outcome.message;
  expect_valid_prefix(path, outcome);
}

TEST(WriteErrors, UnwritableDirectoryNamesTheFile) {
  try {
    McapWriter writer("/nonexistent-dir/x.mcap");
    FAIL();
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos);
    EXPECT_EQ(e.error_number(), ENOENT);
  }
}

}  // namespace
}  // namespace vigor::mcap::test
