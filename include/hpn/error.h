// hpn/error.h: the exception thrown when a dataset, model or report file is unusable.
//
// Bad input to a public function throws std::invalid_argument (sizes, options) or
// std::domain_error (values), in the message shape of hpn/internal/check.h. Problems
// with *files* throw DatasetError, which carries where the problem is (file, field,
// episode, row) and what kind of problem it is, so a caller can react to the kind and
// a person can read the message:
//
//   try {
//     hpn::Dataset d = hpn::ReadDataset("corpus.h5");
//   } catch (const hpn::DatasetError& e) {
//     if (e.kind() == hpn::DatasetErrorKind::kNonFinite) { ... }
//     std::cerr << e.what() << "\n";  // one line: where, what, what to do
//   }
#ifndef HPN_ERROR_H_
#define HPN_ERROR_H_

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace hpn {

enum class DatasetErrorKind {
  kIo,                 // cannot open, read, write or rename
  kEmptyFile,          // zero bytes, or no episodes / rows
  kCorrupted,          // truncated, not HDF5 / CSV, unparsable value
  kWrongFormat,        // a different kind of file (or format version)
  kMissingField,       // a required dataset, attribute or column is absent
  kDimensionMismatch,  // a field's shape disagrees with the metadata
  kNonFinite,          // NaN or Inf in a numeric field
  kOutOfRange,         // a finite value beyond the physical range (kMaxPhysicalMagnitude)
  kUnknownId,          // operator or task id outside the metadata's range
};

// Short lower-case name of a kind ("non-finite value"), used in messages.
const char* ToString(DatasetErrorKind kind);

// Where in a file the problem sits; every part is optional.
struct FileLocation {
  std::string file;
  std::string field;                 // dataset, attribute or CSV column
  std::optional<int64_t> episode;    // episode id
  std::optional<int64_t> row;        // row within the episode (HDF5) or file line (CSV)
};

class DatasetError : public std::runtime_error {
 public:
  // `what` says what is wrong, `hint` what to do about it (may be empty).
  DatasetError(DatasetErrorKind kind, FileLocation where, const std::string& what,
               const std::string& hint = "");

  // The error made again from its kind(), where() and what(), as they crossed a
  // process boundary (a read checked in a child process, src/hdf5_read_guard.h).
  static DatasetError FromParts(DatasetErrorKind kind, FileLocation where, const std::string& message);

  DatasetErrorKind kind() const { return kind_; }
  const FileLocation& where() const { return where_; }

 private:
  struct Formatted {};
  DatasetError(Formatted, DatasetErrorKind kind, FileLocation where, const std::string& message);

  DatasetErrorKind kind_;
  FileLocation where_;
};

}  // namespace hpn

#endif  // HPN_ERROR_H_
