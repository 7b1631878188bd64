#include "hpn/error.h"

#include <utility>

namespace hpn {

const char* ToString(DatasetErrorKind kind) {
  switch (kind) {
    case DatasetErrorKind::kIo: return "i/o error";
    case DatasetErrorKind::kEmptyFile: return "empty file";
    case DatasetErrorKind::kCorrupted: return "corrupted file";
    case DatasetErrorKind::kWrongFormat: return "wrong format";
    case DatasetErrorKind::kMissingField: return "missing field";
    case DatasetErrorKind::kDimensionMismatch: return "dimension mismatch";
    case DatasetErrorKind::kNonFinite: return "non-finite value";
    case DatasetErrorKind::kOutOfRange: return "value out of range";
    case DatasetErrorKind::kUnknownId: return "unknown id";
  }
  return "error";
}

namespace {

// "file 'a.h5', episode 3, row 12, field 'actions': <kind>: <what>. <hint>"
std::string FormatMessage(DatasetErrorKind kind, const FileLocation& where,
                          const std::string& what, const std::string& hint) {
  std::string place;
  auto add = [&place](const std::string& part) {
    place += place.empty() ? part : ", " + part;
  };
  if (!where.file.empty()) add("file '" + where.file + "'");
  if (where.episode) add("episode " + std::to_string(*where.episode));
  if (where.row) add("row " + std::to_string(*where.row));
  if (!where.field.empty()) add("field '" + where.field + "'");
  std::string message = place.empty() ? "" : place + ": ";
  message += std::string(ToString(kind)) + ": " + what;
  if (!hint.empty()) message += " (" + hint + ")";
  return message;
}

}  // namespace

DatasetError::DatasetError(DatasetErrorKind kind, FileLocation where,
                           const std::string& what, const std::string& hint)
    : std::runtime_error(FormatMessage(kind, where, what, hint)),
      kind_(kind),
      where_(std::move(where)) {}

DatasetError::DatasetError(Formatted, DatasetErrorKind kind, FileLocation where, const std::string& message)
    : std::runtime_error(message), kind_(kind), where_(std::move(where)) {}

DatasetError DatasetError::FromParts(DatasetErrorKind kind, FileLocation where, const std::string& message) {
  return DatasetError(Formatted{}, kind, std::move(where), message);
}

}  // namespace hpn
