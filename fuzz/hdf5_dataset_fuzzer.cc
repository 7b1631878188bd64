// libFuzzer target: hpn::ReadDataset on an HDF5 (.h5) file.
#include "dataset_fuzzer.h"

// libhdf5 (1.10.8) sizes some buffers from lengths in the file before it can check them:
// a vlen string that claims 4 GB makes it malloc and clear 2 x 4 GB
// (known_library_crashes/). Under ASan, a malloc above 1 GiB here returns NULL, as it
// would under a memory limit, and libhdf5 reports the failure, so the fuzzer goes on
// past that known case. hpn's own allocations use new, which ASan still reports as an
// out-of-memory finding above the limit.
extern "C" const char* __asan_default_options() {
  return "allocator_may_return_null=1:max_allocation_size_mb=1024";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hpn::fuzz::FuzzDatasetReader(data, size, ".h5");
}
