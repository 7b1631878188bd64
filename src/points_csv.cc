#include "hpn/points_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "hpn/atomic_file.h"
#include "hpn/error.h"
#include "hpn/internal/comma_list.h"

namespace hpn {

Eigen::MatrixXd ReadPointsCsv(const std::string& path, int d) {
  std::ifstream in(path);
  if (!in) throw DatasetError(DatasetErrorKind::kIo, {path}, "cannot open the points file");
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> values;
  int64_t row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string_view> cells = hpn::internal::SplitCommaList(line);
    if (static_cast<int>(cells.size()) == d + 1) cells.erase(cells.begin());
    if (static_cast<int>(cells.size()) != d) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, {path, "", std::nullopt, row},
                         "a row has " + std::to_string(cells.size()) + " values, the flow needs " + std::to_string(d));
    }
    for (std::string_view cell : cells) {
      double v = 0.0;
      const auto parsed = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      const bool number = parsed.ec == std::errc() && parsed.ptr == cell.data() + cell.size();
      if (!number || !std::isfinite(v)) {
        throw DatasetError(number ? DatasetErrorKind::kNonFinite : DatasetErrorKind::kCorrupted,
                           {path, "", std::nullopt, row}, "'" + std::string(cell) + "' is not a finite number");
      }
      values.push_back(v);
    }
  }
  if (values.empty()) throw DatasetError(DatasetErrorKind::kEmptyFile, {path}, "the points file has no rows");
  return Eigen::Map<const Eigen::MatrixXd>(values.data(), d, static_cast<Eigen::Index>(values.size() / d));
}

void WritePointsCsv(const std::string& path, const std::string& header,
                    const std::vector<std::pair<std::string, const Eigen::MatrixXd*>>& labelled_points) {
  WriteTextFileAtomically(path, [&](std::ostream& out) {
    out << header << "\n";
    for (const auto& [label, points] : labelled_points) {
      for (Eigen::Index i = 0; i < points->cols(); ++i) {
        if (!label.empty()) out << label << ",";
        for (Eigen::Index r = 0; r < points->rows(); ++r) out << (r ? "," : "") << (*points)(r, i);
        out << "\n";
      }
    }
  });
}

}  // namespace hpn
