// hpn/atomic_file.h: write a file so that a failure never leaves half of it behind.
//
// The content goes to a temporary file in the target's folder (same file system, so the
// final rename is atomic); Commit() renames it onto the target. If the writer throws, or
// the AtomicFile is destroyed without Commit(), the temporary file is removed and the
// target is untouched: it holds either the old content or the complete new one.
//
//   hpn::AtomicFile out("report.json");
//   std::ofstream(out.temp_path()) << text;
//   out.Commit();
#ifndef HPN_ATOMIC_FILE_H_
#define HPN_ATOMIC_FILE_H_

#include <filesystem>
#include <functional>
#include <ostream>

namespace hpn {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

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

// A text file (CSV, Markdown) the same way: write(stream) fills it, doubles in shortest
// round-trip precision (17 digits); a stream that fails is DatasetError (kIo).
void WriteTextFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write);

}  // namespace hpn

#endif  // HPN_ATOMIC_FILE_H_
