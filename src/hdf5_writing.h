// Writing hpn's HDF5 files (private to the core library): every HDF5 call's status
// checked, and no I/O failure ever reaching HDF5.
//
// HDF5 1.10 cannot survive a failed write to disk: under a full disk or a file-size
// limit the file's close fails, HDF5 frees the file but keeps its identifier, and
// closing it again (at exit, at the latest) crashes the process. So the file is built in
// memory (HDF5's core driver, no backing store), where only running out of memory can
// fail, and Hdf5File::Close() writes the finished image to disk with checked write()
// and close() calls. Every failed call throws Hdf5WriteError, carrying HDF5's error
// stack (which is never printed). The cost: the file's size in memory, twice, while
// it is written.
#ifndef HPN_SRC_HDF5_WRITING_H_
#define HPN_SRC_HDF5_WRITING_H_

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hpn::hdf5 {

// A failed HDF5 call: "<what>: <HDF5's error stack, outermost call first>".
class Hdf5WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws Hdf5WriteError naming `what` when an HDF5 call returned a negative status.
void Check(herr_t status, const std::string& what);

// An HDF5 identifier (file, group, dataset, attribute, dataspace, type, property list)
// that closes itself. The destructor's close is silent, for the way out of an error; a
// close that must succeed is Close().
class Handle {
 public:
  Handle() = default;
  // Throws Hdf5WriteError naming `what` when id is negative (the call failed).
  Handle(hid_t id, const std::string& what);
  ~Handle();
  Handle(Handle&& other) noexcept : id_(other.id_) { other.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t id() const { return id_; }
  // Closes now, checked.
  void Close(const std::string& what);

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// A new HDF5 file for `path`, built in memory. The file at `path` is created at once (an
// unwritable folder fails before any work, and an interrupt finds the temporary file to
// remove); Close() writes the whole image there and closes it, checked. Only a file
// whose Close() returned is complete.
class Hdf5File {
 public:
  explicit Hdf5File(const std::string& path);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  hid_t id() const { return file_.id(); }
  void Close();

 private:
  int fd_ = -1;
  Handle file_;
};

// ---- the pieces of hpn's files ----------------------------------------------------

// A group without modification times (so the same data gives the same bytes).
Handle CreateGroup(hid_t parent, const std::string& name);
// An existing group, or a new one.
Handle OpenOrCreateGroup(hid_t parent, const std::string& name);
// Dataset creation properties without modification times.
Handle UntimedDatasetProperties();
Handle CreateDataset(hid_t parent, const std::string& name, hid_t file_type, hid_t space, hid_t properties);

void WriteStringAttribute(hid_t object, const char* name, const std::string& value);
void WriteStringArrayAttribute(hid_t object, const char* name, const std::vector<std::string>& values);
// One value of `memory_type` (H5T_NATIVE_INT, ...), stored in that type.
void WriteScalarAttribute(hid_t object, const char* name, hid_t memory_type, const void* value);
template <typename T>
void WriteScalarAttribute(hid_t object, const char* name, hid_t memory_type, T value) {
  WriteScalarAttribute(object, name, memory_type, static_cast<const void*>(&value));
}

// A dim x T column-major matrix is a (T, dim) row-major array: written as is.
void WriteMatrix(hid_t group, const char* name, const Eigen::MatrixXd& values);
// A 1-D array of `size` values of memory_type, stored as file_type.
void WriteArray(hid_t group, const char* name, const void* values, hsize_t size, hid_t file_type,
                hid_t memory_type);
template <typename T>
void WriteVector(hid_t group, const char* name, const std::vector<T>& values, hid_t file_type, hid_t memory_type) {
  WriteArray(group, name, values.data(), values.size(), file_type, memory_type);
}

}  // namespace hpn::hdf5

#endif  // HPN_SRC_HDF5_WRITING_H_
