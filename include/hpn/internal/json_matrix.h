// hpn/internal/json_matrix.h: a matrix in a report, as a JSON array of rows. JSON has no
// NaN or Inf: an undefined entry (e.g. a win rate without trials) is null.
#ifndef HPN_INTERNAL_JSON_MATRIX_H_
#define HPN_INTERNAL_JSON_MATRIX_H_

#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace hpn::internal {

template <typename Derived>
nlohmann::json MatrixToJsonRows(const Eigen::MatrixBase<Derived>& m) {
  using Scalar = typename Derived::Scalar;
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      const Scalar v = m(i, j);
      if constexpr (std::is_floating_point_v<Scalar>) {
        row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
      } else {
        row.push_back(v);
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace hpn::internal

#endif  // HPN_INTERNAL_JSON_MATRIX_H_
