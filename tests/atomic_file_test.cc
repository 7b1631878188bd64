#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::TempDir;

size_t CountEntries(const std::filesystem::path& dir) {
  return std::distance(std::filesystem::directory_iterator(dir),
                       std::filesystem::directory_iterator());
}

TEST(AtomicFile, CommitReplacesTarget) {
  TempDir dir;
  testing::WriteBytes(dir / "t.txt", "old");
  WriteFileAtomically(dir / "t.txt", [](const auto& temp) { testing::WriteBytes(temp, "new"); });
  EXPECT_EQ(testing::ReadBytes(dir / "t.txt"), "new");
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

TEST(AtomicFile, ThrowingWriterLeavesTargetAndNoTempFile) {
  TempDir dir;
  testing::WriteBytes(dir / "t.txt", "old");
  EXPECT_THROW(WriteFileAtomically(dir / "t.txt",
                                   [](const auto& temp) {
                                     testing::WriteBytes(temp, "half");
                                     throw std::runtime_error("disk full");
                                   }),
               std::runtime_error);
  EXPECT_EQ(testing::ReadBytes(dir / "t.txt"), "old");
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

TEST(AtomicFile, TempFileSitsBesideTarget) {
  TempDir dir;
  AtomicFile file(dir / "t.h5");
  EXPECT_EQ(file.temp_path().parent_path(), dir.path());
  EXPECT_NE(file.temp_path(), file.target());
}

TEST(AtomicFile, CommitWithoutContentThrows) {
  TempDir dir;
  AtomicFile file(dir / "t.txt");
  EXPECT_THROW(file.Commit(), DatasetError);
}

TEST(AtomicFile, CommitIntoMissingFolderThrowsIoError) {
  TempDir dir;
  try {
    WriteFileAtomically(dir / "no" / "such" / "t.txt",
                        [](const auto& temp) { testing::WriteBytes(temp, "x"); });
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kIo);
  }
}

TEST(AtomicFile, SymlinkIsWrittenThroughAndStaysALink) {
  TempDir dir;
  testing::WriteBytes(dir / "real.txt", "old");
  std::filesystem::create_symlink(dir / "real.txt", dir / "link.txt");
  WriteTextFileAtomically(dir / "link.txt", [](std::ostream& out) { out << "new"; });
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.txt"));
  EXPECT_EQ(testing::ReadBytes(dir / "real.txt"), "new");
  EXPECT_EQ(CountEntries(dir.path()), 2u);
}

void ExpectRefusedAsIo(const std::filesystem::path& target, const std::string& what) {
  try {
    WriteTextFileAtomically(target, [](std::ostream& out) { out << "x"; });
    FAIL() << "wrote over " << target;
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckOutputPath(target), DatasetError);
}

TEST(AtomicFile, DirectoryIsRefusedAndLeftAlone) {
  TempDir dir;
  std::filesystem::create_directory(dir / "out");
  ExpectRefusedAsIo(dir / "out", "directory");
  EXPECT_TRUE(std::filesystem::is_directory(dir / "out"));
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

TEST(AtomicFile, FifoIsRefusedWithoutBlocking) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  ExpectRefusedAsIo(dir / "pipe", "FIFO");
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

TEST(AtomicFile, DashAndOwnStdoutAreStandardOutput) {
  EXPECT_TRUE(IsStandardOutput("-"));
  EXPECT_FALSE(IsStandardOutput("report.json"));
  EXPECT_FALSE(IsStandardOutput("./-x"));
}

// A process killed between writing the temp file and the rename: the old dataset must
// still be at the target, whole and readable.
TEST(AtomicFile, ProcessKilledBeforeRenameLeavesOldDatasetIntact) {
  TempDir dir;
  const auto target = dir / "d.h5";
  const Dataset old_data = testing::SmallArm7Dataset(1);
  WriteDataset(old_data, target);
  const std::string before = testing::ReadBytes(target);

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    AtomicFile file(target);
    WriteHdf5Dataset(testing::SmallArm7Dataset(2), file.temp_path());
    _exit(0);  // dies before Commit(): no destructor, no rename
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(testing::ReadBytes(target), before);
  EXPECT_TRUE(testing::BitIdentical(ReadDataset(target), old_data));
}

}  // namespace
}  // namespace hpn
