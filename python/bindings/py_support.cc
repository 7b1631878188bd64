#include "py_support.h"

#include <cmath>
#include <stdexcept>

namespace hpn::python {

Eigen::MatrixXd Columns(const DoubleArray& rows, const std::string& what, py::ssize_t n, py::ssize_t d,
                        bool finite) {
  if (rows.ndim() != 2 || (n >= 0 && rows.shape(0) != n) || (d >= 0 && rows.shape(1) != d)) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < rows.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(rows.shape(i));
    shape += rows.ndim() == 1 ? ",)" : ")";
    throw std::invalid_argument(what + " is " + shape + ", but must be (" + (n >= 0 ? std::to_string(n) : "N") + ", " +
                                (d >= 0 ? std::to_string(d) : "D") + "): one row per sample");
  }
  const Eigen::Map<const RowMatrix> m(rows.data(), rows.shape(0), rows.shape(1));
  for (Eigen::Index i = 0; finite && i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        throw std::invalid_argument(what + " is " + std::to_string(m(i, j)) + " at row " + std::to_string(i) +
                                    ", column " + std::to_string(j) + ": hpn takes finite values only");
      }
    }
  }
  return m.transpose();
}

py::array_t<double> Rows(const Eigen::MatrixXd& columns) {
  py::array_t<double> out({columns.cols(), columns.rows()});
  Eigen::Map<RowMatrix>(out.mutable_data(), columns.cols(), columns.rows()) = columns.transpose();
  return out;
}

py::array_t<double> Vector(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  Eigen::Map<Eigen::VectorXd>(out.mutable_data(), v.size()) = v;
  return out;
}

py::object ToPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json FromPython(const py::handle& object) {
  // allow_nan=False: JSON has no NaN, and a model file with one is refused anyway.
  const std::string text = py::module_::import("json").attr("dumps")(object, py::arg("allow_nan") = false).cast<std::string>();
  return nlohmann::json::parse(text);
}

}  // namespace hpn::python
