// libFuzzer target: hpn::ReadPointsCsv (src/points_csv.cc, in the core library; compiled into this
// target). The first byte picks the dimension d (1 + byte mod 8), the rest is the file.
#include "fuzz_input.h"
#include "hpn/points_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int d = 1 + data[0] % 8;
  const std::filesystem::path& path = hpn::fuzz::WriteInput(data + 1, size - 1, "points.csv");
  try {
    const Eigen::MatrixXd points = hpn::ReadPointsCsv(path.string(), d);
    hpn::fuzz::Require(points.rows() == d && points.cols() > 0 && points.allFinite(),
                       "ReadPointsCsv returned points of the wrong shape or not finite");
  } catch (const hpn::DatasetError& e) {
    hpn::fuzz::CheckError(e, path);
  }
  return 0;
}
