// hpn/points_csv.h: point files (`hpn flow`'s samples and densities): one point per row, a header row first, an optional leading
// label column (e.g. "generated", "t=0.50"), doubles in round-trip precision.
#ifndef HPN_POINTS_CSV_H_
#define HPN_POINTS_CSV_H_

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace hpn {

// d x N. Throws DatasetError naming the file and row for a missing file, a row without d
// numbers (a leading label column is skipped), a value that is not a number or not
// finite, and a file without rows.
Eigen::MatrixXd ReadPointsCsv(const std::string& path, int d);

// Writes the columns of each matrix as rows under `header`, each prefixed by its label
// unless the label is empty; atomically.
void WritePointsCsv(const std::string& path, const std::string& header,
                    const std::vector<std::pair<std::string, const Eigen::MatrixXd*>>& labelled_points);

}  // namespace hpn

#endif  // HPN_POINTS_CSV_H_
