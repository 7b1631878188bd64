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
#include "hpn/temporary_files.h"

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

// fsync so that after the rename the new content is on disk, not only the new name; a
// write the disk refuses late (delayed allocation on a full disk) fails here.
void SyncFile(const std::filesystem::path& path, const std::filesystem::path& target) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) {
    throw DatasetError(DatasetErrorKind::kIo, {target.string()},
                       "cannot reopen the temporary file " + path.string() + ": " + std::strerror(errno));
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_errno = errno;
  ::close(fd);
  if (!synced) {
    throw DatasetError(DatasetErrorKind::kIo, {target.string()},
                       std::string("cannot flush the new content to disk: ") + std::strerror(sync_errno),
                       "check the disk has room; the old file is unchanged");
  }
}

// Where a chain of symbolic links ends, whether or not anything is there: a dangling
// link is written through, creating its target, as the shell's > does.
std::filesystem::path FollowLinks(std::filesystem::path path) {
  constexpr int kMaxHops = 40;  // the kernel's own limit (ELOOP)
  for (int hop = 0; hop < kMaxHops; ++hop) {
    std::error_code error;
    if (!std::filesystem::is_symlink(path, error)) return path;
    const std::filesystem::path next = std::filesystem::read_symlink(path, error);
    if (error) return path;
    path = next.is_absolute() ? next : path.parent_path() / next;
  }
  throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "too many levels of symbolic links");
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
    const std::filesystem::path followed = FollowLinks(path);
    std::error_code error;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(followed, error);
    return error ? followed : resolved;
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
  // Before the file exists: an interrupt from here on removes it.
  internal::RegisterTemporaryFile(temp_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
  internal::UnregisterTemporaryFile(temp_.string());
}

void AtomicFile::Commit() {
  if (!std::filesystem::exists(temp_)) {
    throw DatasetError(DatasetErrorKind::kIo, {target_.string()},
                       "nothing was written to the temporary file " + temp_.string());
  }
  SyncFile(temp_, target_);
  std::error_code error;
  std::filesystem::rename(temp_, target_, error);
  if (error) {
    throw DatasetError(DatasetErrorKind::kIo, {target_.string()},
                       "cannot rename " + temp_.string() + " onto it: " + error.message(),
                       "check that the folder is writable");
  }
  committed_ = true;
  internal::UnregisterTemporaryFile(temp_.string());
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
    out.close();  // the last buffered bytes are written here, and may not fit
    if (!out) {
      throw DatasetError(DatasetErrorKind::kIo, {target.string()}, "cannot write the file",
                         "check that the folder is writable and the disk has room");
    }
  });
}

}  // namespace hpn
