// libFuzzer target: hpn::ReadDataset on a CSV (.csv) dataset.
#include "dataset_fuzzer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hpn::fuzz::FuzzDatasetReader(data, size, ".csv");
}
