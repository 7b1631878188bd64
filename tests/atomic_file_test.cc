#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/temporary_files.h"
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

// A dangling link (its target not yet made, here through a relative chain of two links)
// is written through: the target is created, the links stay links.
TEST(AtomicFile, DanglingSymlinkIsWrittenThroughToItsTarget) {
  TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  std::filesystem::create_symlink("../real.txt", dir / "sub" / "hop.txt");
  std::filesystem::create_symlink("sub/hop.txt", dir / "link.txt");
  WriteTextFileAtomically(dir / "link.txt", [](std::ostream& out) { out << "new"; });
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.txt"));
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "sub" / "hop.txt"));
  ASSERT_TRUE(std::filesystem::is_regular_file(std::filesystem::symlink_status(dir / "real.txt")));
  EXPECT_EQ(testing::ReadBytes(dir / "real.txt"), "new");
  EXPECT_EQ(CountEntries(dir.path()), 3u);
}

TEST(AtomicFile, SymlinkLoopIsRefusedAsIo) {
  TempDir dir;
  std::filesystem::create_symlink("b", dir / "a");
  std::filesystem::create_symlink("a", dir / "b");
  EXPECT_THROW(WriteTextFileAtomically(dir / "a", [](std::ostream& out) { out << "x"; }), DatasetError);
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

// A child writes a temporary file, tells the parent, and waits to be killed by
// `signal_number`: the handler of RemoveTemporaryFilesOnSignals() must remove the file,
// and the child must still die of the signal, leaving the old target as it was.
void ExpectSignalRemovesTheTemporary(int signal_number) {
  TempDir dir;
  const auto target = dir / "report.json";
  testing::WriteBytes(target, "old");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(signal_number, SIG_DFL);  // as from a terminal, whatever this test inherited
    RemoveTemporaryFilesOnSignals();
    AtomicFile file(target);
    testing::WriteBytes(file.temp_path(), "half of the new content");
    [[maybe_unused]] const ssize_t n = ::write(ready[1], "x", 1);
    for (;;) ::pause();
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_EQ(CountEntries(dir.path()), 2u);  // the temporary file is there
  ASSERT_EQ(::kill(child, signal_number), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), signal_number);
  EXPECT_EQ(CountEntries(dir.path()), 1u);
  EXPECT_EQ(testing::ReadBytes(target), "old");
}

TEST(AtomicFile, SigtermRemovesTheTemporaryAndStillEndsTheProcess) { ExpectSignalRemovesTheTemporary(SIGTERM); }
TEST(AtomicFile, SigintRemovesTheTemporaryAndStillEndsTheProcess) { ExpectSignalRemovesTheTemporary(SIGINT); }

// A committed or abandoned file leaves the registry: its slot is reused, so more files
// than the registry holds can be written one after another.
TEST(AtomicFile, RegistrySlotsAreReleased) {
  TempDir dir;
  for (int i = 0; i < 200; ++i) {
    AtomicFile file(dir / "t.txt");
    testing::WriteBytes(file.temp_path(), "x");
    if (i % 2 == 0) file.Commit();
  }
  EXPECT_TRUE(internal::RegisterTemporaryFile("/nonexistent/probe"));
  internal::UnregisterTemporaryFile("/nonexistent/probe");
}

}  // namespace
}  // namespace hpn
