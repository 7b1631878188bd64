#include "hpn/dataset_io.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "hpn/internal/check.h"

namespace hpn {

DatasetFormat DatasetFormatFromPath(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (extension == ".h5" || extension == ".hdf5") return DatasetFormat::kHdf5;
  if (extension == ".csv") return DatasetFormat::kCsv;
  internal::ThrowInvalidArgument(
      "DatasetFormatFromPath",
      "'" + path.string() + "' has extension '" + extension +
          "', but must end in .h5, .hdf5 or .csv.");
}

Dataset ReadDataset(const std::filesystem::path& path) {
  return DatasetFormatFromPath(path) == DatasetFormat::kHdf5 ? ReadHdf5Dataset(path)
                                                             : ReadCsvDataset(path);
}

void WriteDataset(const Dataset& dataset, const std::filesystem::path& path) {
  if (DatasetFormatFromPath(path) == DatasetFormat::kHdf5) {
    WriteHdf5Dataset(dataset, path);
  } else {
    WriteCsvDataset(dataset, path);
  }
}

}  // namespace hpn
