// Corrupted HDF5 files that crash, hang or exhaust libhdf5 1.10.8 (fuzz/known_library_crashes/)
// end in one DatasetError line, never in a signal: each read is checked first in a forked
// child (src/hdf5_read_guard.h). Also: the child leaves no zombie, the caller's temporaries
// survive a signal to the child, and good files read as before.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/episode_stream.h"
#include "hpn/error.h"
#include "hpn/temporary_files.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::TempDir;

const std::filesystem::path kCrashes =
    std::filesystem::path(HPN_SOURCE_DIR) / "fuzz" / "known_library_crashes" / "hdf5_dataset_fuzzer";

// Sets an environment variable for one test.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnvironment() { ::unsetenv(name_); }

 private:
  const char* name_;
};

// The file's bytes as <name>.h5 in `dir` (the inputs have no extension).
std::filesystem::path AsHdf5(const std::filesystem::path& input, const TempDir& dir) {
  const std::filesystem::path path = dir / (input.filename().string() + ".h5");
  std::filesystem::copy_file(input, path);
  return path;
}

// No child of this process is left, running or as a zombie.
void ExpectNoChildren() {
  errno = 0;
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

// The one-line error a read of `path` throws; fails the test if it returns.
DatasetError ReadError(const std::filesystem::path& path) {
  try {
    ReadDataset(path);
  } catch (const DatasetError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was read without an error";
  return DatasetError(DatasetErrorKind::kIo, {}, "");
}

class KnownLibraryCrash : public ::testing::TestWithParam<std::string> {};

TEST_P(KnownLibraryCrash, IsOneDatasetErrorLineNamingTheFile) {
  // The endless loop's check gives up after 1 s instead of the default 10.
  const ScopedEnvironment limit("HPN_HDF5_CHECK_SECONDS", "1");
  TempDir dir;
  const std::filesystem::path path = AsHdf5(kCrashes / GetParam(), dir);
  const auto start = std::chrono::steady_clock::now();
  const DatasetError e = ReadError(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(e.where().file, path.string()) << e.what();
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  EXPECT_LT(seconds, 2.0) << e.what();  // the limit, plus the child's start and the caller's read
  ExpectNoChildren();
  // The episode stream reads through the same guard.
  EXPECT_THROW(OpenEpisodeStream(path)->Next(), DatasetError);
  ExpectNoChildren();
}

std::vector<std::string> CrashInputs() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kCrashes)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Hdf5ReadGuard, KnownLibraryCrash, ::testing::ValuesIn(CrashInputs()),
                         [](const ::testing::TestParamInfo<std::string>& input) {
                           return input.param.substr(0, input.param.find('-')) + "_" +
                                  input.param.substr(input.param.find('-') + 1, 8);
                         });

TEST(Hdf5ReadGuard, TheCrashesAreThere) { EXPECT_EQ(CrashInputs().size(), 12u); }

TEST(Hdf5ReadGuard, AnEndlessLoopEndsAtTheTimeLimit) {
  const ScopedEnvironment limit("HPN_HDF5_CHECK_SECONDS", "1");
  TempDir dir;
  const DatasetError e = ReadError(AsHdf5(kCrashes / "timeout-082f37a0e4d80347623a1d69f0608053895826db", dir));
  EXPECT_NE(std::string(e.what()).find("libhdf5 did not finish reading it within 1.0 s"), std::string::npos)
      << e.what();
  EXPECT_NE(std::string(e.what()).find("HPN_HDF5_CHECK_SECONDS"), std::string::npos) << e.what();
}

// A variable-length string that claims 4.2 GB: the child's memory limit makes the
// allocation fail inside libhdf5, which reports it, instead of filling memory for 40 s.
TEST(Hdf5ReadGuard, AHugeAllocationFailsInsteadOfFillingMemory) {
  TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  const DatasetError e = ReadError(AsHdf5(kCrashes / "oom-83e2fc8c6b6b49a7cf843bfd589c5f4977493127", dir));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0) << e.what();
}

TEST(Hdf5ReadGuard, AGoodFileReadsAsWithoutTheGuard) {
  TempDir dir;
  const Dataset d = testing::SmallArm7Dataset(2);
  WriteDataset(d, dir / "d.h5");
  const Dataset guarded = ReadDataset(dir / "d.h5");
  ExpectNoChildren();
  const ScopedEnvironment off("HPN_HDF5_CHECK_SECONDS", "0");
  EXPECT_TRUE(testing::BitIdentical(guarded, ReadDataset(dir / "d.h5")));
  EXPECT_TRUE(testing::BitIdentical(guarded, d));
}

// A DatasetError the child's read throws is the caller's, word for word: the same as the
// read gives unchecked.
TEST(Hdf5ReadGuard, TheChildsDatasetErrorIsThrownAsItIs) {
  TempDir dir;
  const std::filesystem::path path = dir / "wrong.h5";
  WriteDataset(testing::SmallArm7Dataset(2), path);
  H5::H5File(path.string(), H5F_ACC_RDWR).openGroup("/").removeAttr("hpn_format");
  const DatasetError guarded = ReadError(path);
  const ScopedEnvironment off("HPN_HDF5_CHECK_SECONDS", "0");
  const DatasetError unchecked = ReadError(path);
  EXPECT_EQ(std::string(guarded.what()), std::string(unchecked.what()));
  EXPECT_EQ(guarded.kind(), unchecked.kind());
  EXPECT_EQ(guarded.where().field, "hpn_format");
}

TEST(Hdf5ReadGuard, ABadTimeLimitIsRefusedNamingTheVariable) {
  TempDir dir;
  WriteDataset(testing::SmallArm7Dataset(2), dir / "d.h5");
  for (const char* bad : {"-1", "ten", "nan", "1e9"}) {
    const ScopedEnvironment limit("HPN_HDF5_CHECK_SECONDS", bad);
    try {
      ReadDataset(dir / "d.h5");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("HPN_HDF5_CHECK_SECONDS is '" + std::string(bad) + "'"), std::string::npos)
          << e.what();
    }
  }
}

// The children of this process (any thread's).
std::vector<pid_t> Children() {
  std::vector<pid_t> children;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "children");
    for (pid_t pid = 0; in >> pid;) children.push_back(pid);
  }
  return children;
}

// Reads the endless-loop input on another thread and sends `signal_number` to the
// child that checks it; returns the read's error message.
std::string MessageWhenTheCheckingChildGets(int signal_number, const TempDir& dir) {
  const ScopedEnvironment limit("HPN_HDF5_CHECK_SECONDS", "30");
  const std::filesystem::path hanging =
      AsHdf5(kCrashes / "timeout-082f37a0e4d80347623a1d69f0608053895826db", dir);
  std::string message = "no error";
  std::thread reader([&] {
    try {
      ReadDataset(hanging);
    } catch (const DatasetError& e) {
      message = e.what();
    }
  });
  std::vector<pid_t> children;
  for (int i = 0; i < 1000 && children.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    children = Children();
  }
  EXPECT_EQ(children.size(), 1u);
  if (children.size() == 1) {
    EXPECT_EQ(::kill(children[0], signal_number), 0);
  }
  reader.join();
  ExpectNoChildren();
  return message;
}

// Which signal ends the child is in the message: here a SIGSEGV, as libhdf5's crashes
// on the other inputs (which of them crash depends on the build and the heap).
TEST(Hdf5ReadGuard, AChildsCrashIsNamedWithItsSignal) {
  TempDir dir;
  const std::string message = MessageWhenTheCheckingChildGets(SIGSEGV, dir);
  EXPECT_NE(message.find("corrupted file: corrupted HDF5 file: libhdf5 crashed reading it (SIGSEGV)"), std::string::npos)
      << message;
}

// SIGTERM to the checking child ends it alone: it does not run the caller's handler,
// which would remove the caller's temporaries (hpn/temporary_files.h).
TEST(Hdf5ReadGuard, ASignalToTheChildLeavesTheCallersTemporaries) {
  TempDir dir;
  RemoveTemporaryFilesOnSignals();
  AtomicFile output(dir / "out.txt");
  testing::WriteBytes(output.temp_path(), "in flight");
  const std::string message = MessageWhenTheCheckingChildGets(SIGTERM, dir);
  ::signal(SIGTERM, SIG_DFL);
  ::signal(SIGINT, SIG_DFL);
  EXPECT_NE(message.find("(SIGTERM)"), std::string::npos) << message;
  // A signal from outside is not the file's fault: the message does not call it damaged.
  EXPECT_NE(message.find("was interrupted"), std::string::npos) << message;
  EXPECT_EQ(message.find("damaged"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::exists(output.temp_path()));
}

}  // namespace
}  // namespace hpn
