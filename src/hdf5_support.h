// HDF5 helpers shared by hpn's dataset and observation files (private to the core
// library): checked reads that turn every problem into a DatasetError naming the file,
// field and episode. Writing is hdf5_writing.h's.
#ifndef HPN_SRC_HDF5_SUPPORT_H_
#define HPN_SRC_HDF5_SUPPORT_H_

#include <H5Cpp.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "hdf5_read_guard.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"

namespace hpn::hdf5 {

// HDF5 prints every error stack to stderr by default; hpn turns them into exceptions. The
// setting is the calling thread's (the library keeps one error stack per thread), so every
// reader and writer calls this on entry.
inline void SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// ---- reading ---------------------------------------------------------------------

// Whether `text` is UTF-8 (RFC 3629: no overlong forms, surrogates or code points past
// U+10FFFF), as JSON needs it: hpn writes a file's names and configuration into JSON (the
// CSV metadata line, the robomimic env_args), which would otherwise fail long after the
// read that accepted them.
inline bool IsUtf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80 ? 1 : (byte >> 5) == 0x6 ? 2 : (byte >> 4) == 0xE ? 3 : (byte >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size()) return false;
    uint32_t code = length == 1 ? byte : byte & (0x7F >> length);
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next >> 6) != 0x2) return false;
      code = (code << 6) | (next & 0x3F);
    }
    const uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

// Deflate, the strongest filter HDF5 ships, compresses by at most ~1032:1, so a dataset
// cannot hold more than this many bytes per byte of file: a corrupted shape that asks
// for more is refused before anything is allocated for it.
constexpr int64_t kMaxExpansion = 1100;

class FieldReader {
 public:
  FieldReader(std::string source, int64_t file_size)
      : source_(std::move(source)),
        file_size_(file_size),
        budget_(kMaxExpansion * file_size + (int64_t{1} << 20)) {}

  // The episode id that locations name, while one episode is read.
  void set_episode(std::optional<int64_t> episode) { episode_ = episode; }

  FileLocation At(const std::string& field) const {
    return {source_, field, episode_, std::nullopt};
  }

  // Says which object the next libhdf5 call reads, for a crash there (hdf5_read_guard.h).
  void Note(const std::string& field) const { NoteReading(At(field)); }

  void RequireAttribute(H5::H5Object& object, const char* name) const {
    Note(name);
    if (!object.attrExists(name)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At(name), "attribute is missing");
    }
  }

  // Charges `count` values of `element_size` bytes against what the file can hold,
  // before they are allocated.
  void Charge(const char* field, int64_t count, int64_t element_size) {
    if (count < 0 || (element_size > 0 && count > budget_ / element_size)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field),
                         "declares " + std::to_string(count) + " values, more than a file of " +
                             std::to_string(file_size_) + " bytes can hold, even compressed");
    }
    budget_ -= count * element_size;
  }

  // Attributes hpn writes hold one value; reading an array into one would overrun it.
  void RequireSingleValue(const H5::Attribute& attribute, const char* name) const {
    if (attribute.getSpace().getSimpleExtentNpoints() != 1) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                         "expected a single value, found " +
                             std::to_string(attribute.getSpace().getSimpleExtentNpoints()));
    }
  }

  H5::DataSet OpenDataset(H5::Group& group, const char* name) const {
    Note(name);
    if (!group.nameExists(name)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At(name), "dataset is missing");
    }
    return group.openDataSet(name);
  }

  // Runs an HDF5 read, turning a library failure into a DatasetError about `field`.
  template <typename Fn>
  auto Guarded(const char* field, Fn&& read) const {
    Note(field);
    try {
      return read();
    } catch (const H5::Exception& e) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field),
                         "cannot be read: " + e.getDetailMsg());
    }
  }

  // `value`, read from `name`, unless it is not UTF-8.
  std::string Text(std::string value, const char* name) const {
    if (!IsUtf8(value)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(name), "is not UTF-8 text",
                         "hpn's files hold their names and configuration as UTF-8");
    }
    return value;
  }

  // Read through the C API: the C++ API's string read copies a null pointer (an empty
  // variable-length string in a damaged file) into std::string.
  std::string ReadString(H5::H5Object& object, const char* name) {
    RequireAttribute(object, name);
    return Text(ReadRawString(object, name), name);
  }

  std::string ReadRawString(H5::H5Object& object, const char* name) {
    return Guarded(name, [&] {
      H5::Attribute attribute = object.openAttribute(name);
      RequireSingleValue(attribute, name);
      if (attribute.getTypeClass() != H5T_STRING) {
        throw DatasetError(DatasetErrorKind::kCorrupted, At(name), "expected a string");
      }
      const H5::StrType file_type = attribute.getStrType();
      if (file_type.isVariableStr()) {
        // The file's character set (h5py writes UTF-8): HDF5 converts no other.
        H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
        type.setCset(file_type.getCset());
        char* text = nullptr;
        attribute.read(type, &text);
        std::string value = text ? text : "";
        H5free_memory(text);
        return value;
      }
      Charge(name, static_cast<int64_t>(file_type.getSize()), 1);
      std::string value(file_type.getSize(), '\0');
      H5::StrType type(H5::PredType::C_S1, value.size());
      type.setCset(file_type.getCset());
      type.setStrpad(file_type.getStrpad());
      attribute.read(type, value.data());
      value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
      if (file_type.getStrpad() == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
      return value;
    });
  }

  std::vector<std::string> ReadStringArray(H5::H5Object& object, const char* name) {
    RequireAttribute(object, name);
    return Guarded(name, [&] {
      H5::Attribute attribute = object.openAttribute(name);
      H5::DataSpace space = attribute.getSpace();
      if (space.getSimpleExtentNdims() != 1) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 1-D array of strings");
      }
      hsize_t size = 0;
      space.getSimpleExtentDims(&size);
      Charge(name, static_cast<int64_t>(size), static_cast<int64_t>(sizeof(char*)));
      const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
      std::vector<char*> pointers(size, nullptr);
      attribute.read(type, pointers.data());
      std::vector<std::string> values;
      for (const char* p : pointers) values.emplace_back(p ? p : "");
      H5Dvlen_reclaim(type.getId(), space.getId(), H5P_DEFAULT, pointers.data());
      for (std::string& value : values) value = Text(std::move(value), name);
      return values;
    });
  }

  // An integer attribute (an id, a count) is read whatever integer or float type it is
  // stored in, and refused unless it holds an integer that fits T.
  template <typename T>
  T ReadScalar(H5::H5Object& object, const char* name, const H5::PredType& type) const {
    RequireAttribute(object, name);
    return Guarded(name, [&] {
      H5::Attribute attribute = object.openAttribute(name);
      RequireSingleValue(attribute, name);
      if constexpr (std::is_integral_v<T>) {
        return ReadInteger<T>(attribute, name);
      } else {
        T value{};
        attribute.read(type, &value);
        return value;
      }
    });
  }

  // HDF5 would convert 1.5 to 1, NaN to 0 and 2^40 to INT_MAX without a word: an
  // operator id of 1.5 would move the episode to operator 1.
  template <typename T>
  T ReadInteger(const H5::Attribute& attribute, const char* name) const {
    const H5T_class_t type_class = attribute.getTypeClass();
    if (type_class == H5T_FLOAT) {
      double value = 0.0;
      attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
      return ToInteger<T>(value, At(name));
    }
    if (type_class != H5T_INTEGER) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(name), "expected an integer");
    }
    if (attribute.getIntType().getSign() == H5T_SGN_NONE) {
      uint64_t value = 0;
      attribute.read(H5::PredType::NATIVE_UINT64, &value);
      return ToInteger<T>(value, At(name));
    }
    int64_t value = 0;
    attribute.read(H5::PredType::NATIVE_INT64, &value);
    return ToInteger<T>(value, At(name));
  }

  // `value` as a T, or a DatasetError at `where` unless it is an integer T can hold.
  template <typename T, typename U>
  static T ToInteger(U value, const FileLocation& where) {
    if constexpr (std::is_floating_point_v<U>) {
      // T's range as doubles: [-2^digits, 2^digits) signed, [0, 2^digits) unsigned, exact.
      const double limit = std::ldexp(1.0, std::numeric_limits<T>::digits);
      const double lowest = std::is_signed_v<T> ? -limit : 0.0;
      if (!std::isfinite(value) || value != std::floor(value)) {
        throw DatasetError(DatasetErrorKind::kCorrupted, where,
                           "is " + internal::FormatValue(value) + ", but must be an integer");
      }
      if (value < lowest || value >= limit) {
        throw DatasetError(DatasetErrorKind::kCorrupted, where,
                           "is " + internal::FormatValue(value) + ", out of the range of its integer type");
      }
      return static_cast<T>(value);
    } else {
      if (!std::in_range<T>(value)) {
        throw DatasetError(DatasetErrorKind::kCorrupted, where,
                           "is " + std::to_string(value) + ", out of the range of its integer type");
      }
      return static_cast<T>(value);
    }
  }

  // Reads a (T, dim) array into a dim x T matrix, checking the shape first.
  Eigen::MatrixXd ReadMatrix(H5::Group& group, const char* name, int64_t t, int dim) {
    H5::DataSet dataset = OpenDataset(group, name);
    return Guarded(name, [&] {
      H5::DataSpace space = dataset.getSpace();
      hsize_t dims[2] = {0, 0};
      if (space.getSimpleExtentNdims() != 2) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 2-D array (T, dim)");
      }
      space.getSimpleExtentDims(dims);
      if (static_cast<int64_t>(dims[0]) != t || static_cast<int64_t>(dims[1]) != dim) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "shape is (" + std::to_string(dims[0]) + ", " +
                               std::to_string(dims[1]) + "), expected (" +
                               std::to_string(t) + ", " + std::to_string(dim) + ")",
                           "num_samples and the metadata's names fix the shape");
      }
      Charge(name, t, int64_t{dim} * static_cast<int64_t>(sizeof(double)));
      Eigen::MatrixXd values(dim, t);
      dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE);
      return values;
    });
  }

  template <typename T>
  std::vector<T> ReadVector(H5::Group& group, const char* name, int64_t t,
                            const H5::PredType& type) {
    H5::DataSet dataset = OpenDataset(group, name);
    return Guarded(name, [&] {
      H5::DataSpace space = dataset.getSpace();
      hsize_t size = 0;
      if (space.getSimpleExtentNdims() != 1) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "expected a 1-D array (T,)");
      }
      space.getSimpleExtentDims(&size);
      if (static_cast<int64_t>(size) != t) {
        throw DatasetError(DatasetErrorKind::kDimensionMismatch, At(name),
                           "length is " + std::to_string(size) + ", expected " +
                               std::to_string(t));
      }
      Charge(name, t, static_cast<int64_t>(sizeof(T)));
      std::vector<T> values(t);
      if constexpr (std::is_integral_v<T>) {
        if (dataset.getTypeClass() == H5T_FLOAT) {  // integers stored as floats: each checked
          Charge(name, t, static_cast<int64_t>(sizeof(double)));
          std::vector<double> stored(t);
          dataset.read(stored.data(), H5::PredType::NATIVE_DOUBLE);
          for (int64_t i = 0; i < t; ++i) values[i] = ToInteger<T>(stored[i], {source_, name, episode_, i});
          return values;
        }
      }
      dataset.read(values.data(), type);
      return values;
    });
  }

 protected:
  std::string source_;
  std::optional<int64_t> episode_;
  int64_t file_size_;
  int64_t budget_;  // bytes the rest of the file can still hold
};

}  // namespace hpn::hdf5

#endif  // HPN_SRC_HDF5_SUPPORT_H_
