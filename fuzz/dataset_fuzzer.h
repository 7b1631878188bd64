// fuzz/dataset_fuzzer.h: the body of the HDF5 and CSV dataset fuzzers. A file either
// reads, and then writes and reads back bit for bit, or throws a one-line DatasetError
// naming it; anything else (a crash, a sanitizer report, another exception) is a finding.
#ifndef HPN_FUZZ_DATASET_FUZZER_H_
#define HPN_FUZZ_DATASET_FUZZER_H_

#include <string>

#include "fuzz_input.h"
#include "hpn/dataset_io.h"
#include "test_util.h"  // BitIdentical

namespace hpn::fuzz {

inline int FuzzDatasetReader(const uint8_t* data, size_t size, const std::string& extension) {
  const std::filesystem::path& path = WriteInput(data, size, "input" + extension);
  Dataset dataset;
  try {
    dataset = ReadDataset(path);
  } catch (const DatasetError& e) {
    CheckError(e, path);
    return 0;
  }
  // What was read is valid, so it must write and read back unchanged.
  const std::filesystem::path& copy = ScratchPath("copy" + extension);
  WriteDataset(dataset, copy);
  Require(testing::BitIdentical(dataset, ReadDataset(copy)),
          "a dataset read from the input does not survive a write and a read");
  return 0;
}

}  // namespace hpn::fuzz

#endif  // HPN_FUZZ_DATASET_FUZZER_H_
