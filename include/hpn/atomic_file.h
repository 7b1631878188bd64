// hpn/atomic_file.h: write an output so that a failure never leaves half of it behind, and
// never write over something that is not a file.
//
// The content goes to a temporary file beside the target (same file system, so the
// final rename is atomic); Commit() renames it onto the target. If the writer throws, or
// the AtomicFile is destroyed without Commit(), the temporary file is removed and the
// target is untouched: it holds either the old content or the complete new one.
//
// Where the target is:
//   a regular file, or nothing yet      written as above
//   a symlink to a regular file         written through: the temporary file goes beside
//                                       the link's resolved target and replaces it; the
//                                       link stays a link
//   "-", or the process's own standard  text outputs (WriteTextFileAtomically) go to
//   output (/dev/stdout, /dev/fd/1)     standard output directly; a file-only format
//                                       (HDF5) is refused
//   a directory, device, FIFO, socket   refused before anything is written
//
//   hpn::WriteTextFileAtomically("report.json", [&](std::ostream& out) { out << text; });
#ifndef HPN_ATOMIC_FILE_H_
#define HPN_ATOMIC_FILE_H_

#include <filesystem>
#include <functional>
#include <ostream>

namespace hpn {

// Whether `path` is "-" or names this process's standard output.
bool IsStandardOutput(const std::filesystem::path& path);

// Throws DatasetError (kIo) if `path` exists and is not a regular file (or a link to one),
// naming what it is; the CLI calls it on output flags before any work.
void CheckOutputPath(const std::filesystem::path& path);

class AtomicFile {
 public:
  // Throws DatasetError (kIo) for a target that cannot be written as a file (see above).
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // The path the content lands at: the target, or a symlink's resolved target.
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp_path() const { return temp_; }

  // Flushes the temporary file to disk and renames it onto the target. Throws
  // DatasetError (kIo) if either step fails; the target is then unchanged.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Calls write(temp_path), then commits. Whatever `write` throws propagates, and the
// target is left as it was.
void WriteFileAtomically(const std::filesystem::path& target,
                         const std::function<void(const std::filesystem::path&)>& write);

// A text output (a report, a CSV) the same way, or straight to standard output for "-":
// write(stream) fills it, doubles in shortest round-trip precision (17 digits); a stream
// that fails is DatasetError (kIo).
void WriteTextFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write);

}  // namespace hpn

#endif  // HPN_ATOMIC_FILE_H_
