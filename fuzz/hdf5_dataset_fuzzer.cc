// libFuzzer target: hpn::ReadDataset on an HDF5 (.h5) file.
#include <cstdlib>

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

// hpn checks each HDF5 read in a forked child first (src/hdf5_read_guard.h): a crash or
// an endless loop inside libhdf5 ends the child, and the read throws one DatasetError
// line. The child's time limit must end well before the fuzzer's own -timeout (10 s in
// `make fuzz`), which would otherwise report the wait as a hang: 2 s, unless set.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  setenv("HPN_HDF5_CHECK_SECONDS", "2", /*overwrite=*/0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hpn::fuzz::FuzzDatasetReader(data, size, ".h5");
}
