#include "hdf5_writing.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <new>

#include "hdf5_support.h"

namespace hpn::hdf5 {

namespace {

struct StackEntry {
  std::string function, description;
};

herr_t AppendEntry(unsigned, const H5E_error2_t* entry, void* entries) {
  static_cast<std::vector<StackEntry>*>(entries)->push_back(
      {entry->func_name ? entry->func_name : "?", entry->desc ? entry->desc : ""});
  return 0;
}

// The calling thread's error stack, then cleared: the call that failed and the innermost
// cause ("H5Dcreate2(): unable to create dataset (H5L__link_cb(): name already
// exists)"), on one line.
std::string ErrorStack() {
  std::vector<StackEntry> entries;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, AppendEntry, &entries);
  H5Eclear2(H5E_DEFAULT);
  if (entries.empty()) return "HDF5 gave no reason";
  std::string text = entries.front().function + "(): " + entries.front().description;
  if (entries.size() > 1) text += " (" + entries.back().function + "(): " + entries.back().description + ")";
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

[[noreturn]] void FailWithErrno(const std::string& what) { throw Hdf5WriteError(what + ": " + std::strerror(errno)); }

void WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, std::min<size_t>(size, size_t{1} << 30));
    if (written < 0) {
      if (errno == EINTR) continue;
      FailWithErrno("write the file");
    }
    data += written;
    size -= static_cast<size_t>(written);
  }
}

[[noreturn]] void Fail(const std::string& what) { throw Hdf5WriteError(what + ": " + ErrorStack()); }

herr_t CloseId(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE: return H5Fclose(id);
    case H5I_GROUP: return H5Gclose(id);
    case H5I_DATASET: return H5Dclose(id);
    case H5I_ATTR: return H5Aclose(id);
    case H5I_DATASPACE: return H5Sclose(id);
    case H5I_DATATYPE: return H5Tclose(id);
    case H5I_GENPROP_LST: return H5Pclose(id);
    default: return H5Idec_ref(id) < 0 ? -1 : 0;
  }
}

Handle StringType(size_t size) {
  Handle type(H5Tcopy(H5T_C_S1), "copy the string type");
  Check(H5Tset_size(type.id(), size), "set the string type's size");
  return type;
}

Handle Space(hsize_t size) { return Handle(H5Screate_simple(1, &size, nullptr), "create a dataspace"); }

}  // namespace

void Check(herr_t status, const std::string& what) {
  if (status < 0) Fail(what);
}

Handle::Handle(hid_t id, const std::string& what) : id_(id) {
  if (id_ < 0) Fail(what);
}

Handle::~Handle() {
  if (id_ >= 0) {
    CloseId(id_);  // on the way out of an error: the first failure is the one reported
    H5Eclear2(H5E_DEFAULT);
  }
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Handle old(std::move(*this));
    id_ = other.id_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::Close(const std::string& what) {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  Check(CloseId(id), what);
}

Hdf5File::Hdf5File(const std::string& path) {
  SilenceHdf5();  // failures are read into Hdf5WriteError instead
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) FailWithErrno("create the file");
  Handle access(H5Pcreate(H5P_FILE_ACCESS), "create file access properties");
  // In memory, grown 4 MiB at a time; nothing of it reaches `path` but through Close().
  Check(H5Pset_fapl_core(access.id(), size_t{4} << 20, /*backing_store=*/false), "use the core driver");
  file_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id()), "create the file");
}

Hdf5File::~Hdf5File() {
  if (fd_ >= 0) ::close(fd_);
}

void Hdf5File::Close() {
  Check(H5Fflush(file_.id(), H5F_SCOPE_GLOBAL), "flush the file");
  const ssize_t size = H5Fget_file_image(file_.id(), nullptr, 0);
  if (size < 0) Fail("get the file's image");
  std::unique_ptr<char[]> image(new (std::nothrow) char[static_cast<size_t>(size)]);
  if (image == nullptr) {
    throw Hdf5WriteError("hold the file's " + std::to_string(size) + " bytes in memory a second time: free memory");
  }
  if (H5Fget_file_image(file_.id(), image.get(), static_cast<size_t>(size)) != size) Fail("get the file's image");
  file_.Close("close the file");
  WriteAll(fd_, image.get(), static_cast<size_t>(size));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) FailWithErrno("close the file");
}

Handle CreateGroup(hid_t parent, const std::string& name) {
  Handle properties(H5Pcreate(H5P_GROUP_CREATE), "create group properties");
  Check(H5Pset_obj_track_times(properties.id(), false), "turn off modification times");
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, properties.id(), H5P_DEFAULT),
                "create group " + name);
}

Handle OpenOrCreateGroup(hid_t parent, const std::string& name) {
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  Check(exists, "look up " + name);
  return exists > 0 ? Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name)
                    : CreateGroup(parent, name);
}

Handle UntimedDatasetProperties() {
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), "create dataset properties");
  Check(H5Pset_obj_track_times(properties.id(), false), "turn off modification times");
  return properties;
}

Handle CreateDataset(hid_t parent, const std::string& name, hid_t file_type, hid_t space, hid_t properties) {
  return Handle(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, properties, H5P_DEFAULT),
                "create dataset " + name);
}

void WriteStringAttribute(hid_t object, const char* name, const std::string& value) {
  const Handle type = StringType(H5T_VARIABLE);
  const Handle space(H5Screate(H5S_SCALAR), "create a dataspace");
  const Handle attribute(H5Acreate2(object, name, type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                         std::string("create attribute ") + name);
  const char* text = value.c_str();
  Check(H5Awrite(attribute.id(), type.id(), &text), std::string("write attribute ") + name);
}

void WriteStringArrayAttribute(hid_t object, const char* name, const std::vector<std::string>& values) {
  const Handle type = StringType(H5T_VARIABLE);
  const Handle space = Space(values.size());
  const Handle attribute(H5Acreate2(object, name, type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                         std::string("create attribute ") + name);
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  Check(H5Awrite(attribute.id(), type.id(), pointers.data()), std::string("write attribute ") + name);
}

void WriteScalarAttribute(hid_t object, const char* name, hid_t memory_type, const void* value) {
  const Handle space(H5Screate(H5S_SCALAR), "create a dataspace");
  const Handle attribute(H5Acreate2(object, name, memory_type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                         std::string("create attribute ") + name);
  Check(H5Awrite(attribute.id(), memory_type, value), std::string("write attribute ") + name);
}

void WriteMatrix(hid_t group, const char* name, const Eigen::MatrixXd& values) {
  const hsize_t dims[2] = {static_cast<hsize_t>(values.cols()), static_cast<hsize_t>(values.rows())};
  const Handle space(H5Screate_simple(2, dims, nullptr), "create a dataspace");
  const Handle dataset = CreateDataset(group, name, H5T_IEEE_F64LE, space.id(), UntimedDatasetProperties().id());
  Check(H5Dwrite(dataset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
        std::string("write dataset ") + name);
}

void WriteArray(hid_t group, const char* name, const void* values, hsize_t size, hid_t file_type,
                hid_t memory_type) {
  const Handle space = Space(size);
  const Handle dataset = CreateDataset(group, name, file_type, space.id(), UntimedDatasetProperties().id());
  if (size == 0) return;
  Check(H5Dwrite(dataset.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values),
        std::string("write dataset ") + name);
}

}  // namespace hpn::hdf5
