#include "hpn/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "hpn/error.h"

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
                       std::string("cannot reopen the temporary file: ") +
                           std::strerror(errno));
  }
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(MakeTempPath(target_)) {}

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
  AtomicFile file(target);
  write(file.temp_path());
  file.Commit();
}

void WriteTextFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write) {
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
