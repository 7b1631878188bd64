#include "hpn/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include "hpn/error.h"
#include "hpn/job_ranks.h"

namespace hpn {

namespace {

std::filesystem::path MakeTempPath(const std::filesystem::path& target) {
  // Same folder as the target (rename is atomic only within one file system); pid and
  // a counter keep concurrent writers apart.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temp = target;
  temp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return temp;
}

// fsync so that after the rename the new content is on disk, not only the new name.
void SyncFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) {
    throw DatasetError(DatasetErrorKind::kIo, {path.string()},
                       std::string("cannot reopen the temporary file: ") + std::strerror(errno));
  }
  ::fsync(fd);
  ::close(fd);
}

// What a non-regular file is, in words; empty for a regular file or nothing.
std::string NotAFile(const struct stat& s) {
  if (S_ISREG(s.st_mode)) return "";
  if (S_ISDIR(s.st_mode)) return "a directory";
  if (S_ISFIFO(s.st_mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(s.st_mode)) return "a socket";
  if (S_ISCHR(s.st_mode) || S_ISBLK(s.st_mode)) return "a device";
  return "not a regular file";
}

// The file the content must land at: the path, or a symlink's resolved target. Throws
// for anything that exists and is not a regular file.
std::filesystem::path ResolveTarget(const std::filesystem::path& path) {
  struct stat s;
  if (::stat(path.c_str(), &s) != 0) {
    // Nothing there (or a dangling link): a new file, through the link if it is one.
    std::error_code error;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
    return error ? path : resolved;
  }
  const std::string what = NotAFile(s);
  if (!what.empty()) {
    throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "the output is " + what + ", not a file",
                       "name a file to write (or - for standard output, where the output is text)");
  }
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::canonical(path, error);
  return error ? path : resolved;
}

}  // namespace

bool IsStandardOutput(const std::filesystem::path& path) {
  if (path == "-") return true;
  struct stat target, out;
  if (::stat(path.c_str(), &target) != 0 || ::fstat(STDOUT_FILENO, &out) != 0) return false;
  // /dev/stdout, /dev/fd/1, /proc/self/fd/1, the terminal, or the very file stdout is
  // redirected to: the same file as fd 1, so write to fd 1 rather than replace it.
  return target.st_dev == out.st_dev && target.st_ino == out.st_ino;
}

void CheckOutputPath(const std::filesystem::path& path) {
  if (!IsStandardOutput(path)) ResolveTarget(path);
}

AtomicFile::AtomicFile(std::filesystem::path target) {
  if (IsStandardOutput(target)) {
    throw DatasetError(DatasetErrorKind::kIo, {target.string()}, "this output cannot go to standard output",
                       "name a file (a binary format such as HDF5 needs one)");
  }
  target_ = ResolveTarget(target);
  temp_ = MakeTempPath(target_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::Commit() {
  if (!std::filesystem::exists(temp_)) {
    throw DatasetError(DatasetErrorKind::kIo, {target_.string()},
                       "nothing was written to the temporary file " + temp_.string());
  }
  SyncFile(temp_);
  std::error_code error;
  std::filesystem::rename(temp_, target_, error);
  if (error) {
    throw DatasetError(DatasetErrorKind::kIo, {target_.string()},
                       "cannot rename " + temp_.string() + " onto it: " + error.message(),
                       "check that the folder is writable");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& target,
                         const std::function<void(const std::filesystem::path&)>& write) {
  if (!IsRootRank()) return;  // one job, one copy of each output: rank 0's
  AtomicFile file(target);
  write(file.temp_path());
  file.Commit();
}

void WriteTextFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write) {
  if (!IsRootRank()) return;
  if (IsStandardOutput(target)) {
    const std::streamsize precision = std::cout.precision(17);
    write(std::cout);
    std::cout.flush();
    std::cout.precision(precision);
    if (!std::cout) throw DatasetError(DatasetErrorKind::kIo, {"<standard output>"}, "cannot write");
    return;
  }
  WriteFileAtomically(target, [&](const std::filesystem::path& temp) {
    std::ofstream out(temp);
    out.precision(17);
    write(out);
    out.flush();
    if (!out) {
      throw DatasetError(DatasetErrorKind::kIo, {target.string()}, "cannot write the file",
                         "check that the folder is writable and the disk has room");
    }
  });
}

}  // namespace hpn
