#include "model_file.h"

#include <fstream>
#include <limits>
#include <sstream>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "hpn/internal/json_field.h"
#include "hpn/models/model_io.h"

namespace hpn::models::model_file {

using hpn::internal::GetJsonField;

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}


// "prefix.key", or "key" at the top level.
std::string FieldName(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string ElementName(const std::string& field, size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

// Shortest round-trip text ("1e+308").
std::string Format(double value) { return hpn::internal::FormatValue(value); }

void CheckFinite(double value, const std::string& source, const std::string& field) {
  if (!std::isfinite(value)) {
    throw DatasetError(DatasetErrorKind::kNonFinite, {source, field},
                       "the value is " + Format(value),
                       "train the model again or check the copy");
  }
}

// Every value finite with |value| <= bound; `what` says why the bound holds.
void CheckMagnitudes(const Eigen::VectorXd& values, double bound, const char* what,
                     const std::string& source, const std::string& field) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    CheckFinite(values[i], source, ElementName(field, i));
    if (std::abs(values[i]) > bound) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, ElementName(field, i)},
                         Format(values[i]) + " is beyond +/-" + Format(bound) + ": " + what,
                         "train the model again or check the copy");
    }
  }
}

// Every value finite and in [kMinScale, kMaxScale] (normaliser scales, noise sigmas).
void CheckScales(const Eigen::VectorXd& values, const std::string& source,
                 const std::string& field) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    CheckFinite(values[i], source, ElementName(field, i));
    if (!(values[i] > 0.0)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, ElementName(field, i)},
                         Format(values[i]) + ", but must be positive");
    }
    if (values[i] < kMinScale || values[i] > kMaxScale) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, ElementName(field, i)},
                         Format(values[i]) + " is outside [" + Format(kMinScale) + ", " +
                             Format(kMaxScale) +
                             "]: training floors scales at 1e-8 and sigmas at 1e-9, and "
                             "float32 scoring divides by them",
                         "train the model again or check the copy");
    }
  }
}

// An integer in [low, high]. GetJsonField<int> would cast a JSON float such as 1e30 to
// int, which is undefined behaviour; only JSON integers are taken.
int64_t IntegerValue(const Json& value, int64_t low, int64_t high, const std::string& source,
                     const std::string& field) {
  if (value.is_number_integer()) {
    // Unsigned JSON integers above INT64_MAX would wrap in get<int64_t>().
    const bool fits = !value.is_number_unsigned() ||
                      value.get<uint64_t>() <= static_cast<uint64_t>(high);
    const int64_t v = value.get<int64_t>();
    if (fits && v >= low && v <= high) return v;
  }
  const std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  throw DatasetError(DatasetErrorKind::kCorrupted, {source, field},
                     text.substr(0, 40) + " is not an integer in [" + std::to_string(low) +
                         ", " + std::to_string(high) + "]");
}

int64_t GetInteger(const Json& j, const std::string& key, int64_t low, int64_t high,
                   const std::string& source, const std::string& prefix) {
  return IntegerValue(GetJsonField<Json>(j, key, source, prefix), low, high, source,
                      FieldName(prefix, key));
}

int GetDimension(const Json& j, const std::string& key, const std::string& source,
                 const std::string& prefix) {
  return static_cast<int>(
      GetInteger(j, key, 1, std::numeric_limits<int>::max(), source, prefix));
}

// Layer widths (each >= 1); `min_size` entries at least.
std::vector<int> GetWidths(const Json& j, const std::string& key, size_t min_size,
                           const std::string& source, const std::string& prefix) {
  const Json list = GetJsonField<Json>(j, key, source, prefix);
  const std::string field = FieldName(prefix, key);
  if (!list.is_array() || list.size() < min_size) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, field},
                       "expected a list of at least " + std::to_string(min_size) +
                           " layer widths");
  }
  std::vector<int> widths;
  for (size_t i = 0; i < list.size(); ++i) {
    widths.push_back(static_cast<int>(IntegerValue(
        list[i], 1, std::numeric_limits<int>::max(), source, ElementName(field, i))));
  }
  return widths;
}


// Reads a vector field and checks its length. Every length is checked against the
// file's own array before a model is built, so a corrupted width or dimension cannot
// make the loader allocate more than the file holds.
Eigen::VectorXd GetVector(const Json& j, const std::string& key, int64_t size,
                          const std::string& source, const std::string& prefix) {
  const auto values = GetJsonField<std::vector<double>>(j, key, source, prefix);
  if (static_cast<int64_t>(values.size()) != size) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, FieldName(prefix, key)},
                       "has " + std::to_string(values.size()) + " values, expected " +
                           (size < 0 ? std::string("more than fit in an int")
                                     : std::to_string(size)));
  }
  return ToEigen(values);
}


// The file's JSON object; DatasetError if it is missing, empty or not a JSON object.
Json ReadJsonObject(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw DatasetError(DatasetErrorKind::kIo, {source}, "no such model file");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream stream;
  stream << in.rdbuf();
  const std::string text = stream.str();
  if (text.empty()) {
    throw DatasetError(DatasetErrorKind::kEmptyFile, {source}, "the model file is empty");
  }
  // A dataset given for a model (swapped --data and --dynamics) would otherwise read as
  // "not valid JSON".
  if (const auto format = DatasetFormatFromContent(text)) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source},
                       std::string("this is an hpn dataset (") +
                           (*format == DatasetFormat::kHdf5 ? "HDF5" : "CSV") +
                           "), not a model file",
                       "give the dataset where a dataset is asked for; model files are the JSON files "
                       "'hpn train', 'hpn flow train' and 'hpn pixel train' write");
  }
  Json j = hpn::internal::ParseJsonRefusingRepeatedKeys(text, source);
  if (j.is_discarded() || !j.is_object()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source},
                       "not valid JSON (truncated or corrupted?)",
                       "train the model again or check the copy");
  }
  return j;
}

void CheckModelHeader(const Json& j, const std::string& kind, const std::string& source) {
  if (!j.contains("hpn_model")) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "hpn_model"},
                       "a JSON file, but not an hpn model");
  }
  const auto found = GetJsonField<std::string>(j, "hpn_model", source);
  if (found != kind) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "hpn_model"},
                       "this is a " + found + " model, but a " + kind + " model is needed");
  }
  const int64_t version = GetInteger(j, "format_version", std::numeric_limits<int64_t>::min(),
                                     std::numeric_limits<int64_t>::max(), source);
  if (version < 1 || version > kModelFormatVersion) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "format_version"},
                       "model format version " + std::to_string(version) +
                           " is not supported (this hpn reads 1.." +
                           std::to_string(kModelFormatVersion) + ")",
                       "upgrade hpn to read newer files");
  }
}

Json ReadModelFile(const std::filesystem::path& path, const std::string& kind) {
  Json j = ReadJsonObject(path);
  CheckModelHeader(j, kind, path.string());
  return j;
}

}  // namespace hpn::models::model_file
