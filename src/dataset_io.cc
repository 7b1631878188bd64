#include "hpn/dataset_io.h"

#include "hpn/atomic_file.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "metadata_json.h"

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

std::optional<DatasetFormat> DatasetFormatFromContent(std::string_view head) {
  constexpr std::string_view kHdf5Signature("\x89HDF\r\n\x1a\n", 8);
  if (head.starts_with(kHdf5Signature)) return DatasetFormat::kHdf5;
  if (head.starts_with(internal::kCsvDatasetMagic)) return DatasetFormat::kCsv;
  return std::nullopt;
}

namespace internal {

void RefuseModelFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  // hpn writes JSON keys sorted, so "hpn_model" comes within the first few hundred bytes.
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const size_t first = head.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || head[first] != '{') return;
  std::string what = "this is a JSON file, not a dataset";
  const size_t key = head.find("\"hpn_model\"");
  if (key != std::string::npos) {
    const size_t open = head.find('"', head.find(':', key));
    const size_t close = open == std::string::npos ? open : head.find('"', open + 1);
    const std::string kind =
        close == std::string::npos ? "" : head.substr(open + 1, close - open - 1);
    // Named only when it looks like one ("dynamics"), so the message stays one line.
    if (!kind.empty() && kind.size() <= 32 &&
        std::all_of(kind.begin(), kind.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; })) {
      what = "this is an hpn " + kind + " model file, not a dataset";
    }
  }
  throw DatasetError(DatasetErrorKind::kWrongFormat, {path.string()}, what,
                     "datasets are the .h5 or .csv files 'hpn generate' writes; give the model "
                     "file where a model is asked for");
}

DatasetFormat DatasetFormatOfInput(const std::filesystem::path& path) {
  try {
    return DatasetFormatFromPath(path);
  } catch (const std::invalid_argument&) {
    // A model file is usually named .json: say what it is rather than that its name is wrong.
    RefuseModelFile(path);
    throw;
  }
}

}  // namespace internal

Dataset ReadDataset(const std::filesystem::path& path) {
  return internal::DatasetFormatOfInput(path) == DatasetFormat::kHdf5 ? ReadHdf5Dataset(path) : ReadCsvDataset(path);
}

void WriteDataset(const Dataset& dataset, const std::filesystem::path& path) {
  if (!IsStandardOutput(path) && DatasetFormatFromPath(path) == DatasetFormat::kHdf5) {
    WriteHdf5Dataset(dataset, path);
  } else {
    WriteCsvDataset(dataset, path);
  }
}

}  // namespace hpn
