// What the binding files of the Python module share: the (N, D) <-> D x N conversions
// (numpy rows are samples, hpn's columns are), JSON <-> Python objects, and the
// dataset wrapper that keeps a dataset's flattened table alive under its views.
#ifndef HPN_PYTHON_BINDINGS_PY_SUPPORT_H_
#define HPN_PYTHON_BINDINGS_PY_SUPPORT_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/habits/habit_model.h"

namespace hpn::python {

namespace py = pybind11;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// What every array argument is taken as: C-contiguous float64 (numpy converts others once).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A view into hpn's data is not to be written through: numpy raises on writes.
template <typename T>
py::array_t<T> ReadOnly(py::array_t<T> a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// Rows (N, D) as a D x N matrix. Throws ValueError naming `what` (e.g. "predict:
// states") unless `rows` is 2-D with N rows (n < 0: any N) and D columns (d < 0: any D),
// and (with `finite`) has no NaN or Inf.
Eigen::MatrixXd Columns(const DoubleArray& rows, const std::string& what, py::ssize_t n = -1, py::ssize_t d = -1,
                        bool finite = true);
// A D x N matrix as a new (N, D) array.
py::array_t<double> Rows(const Eigen::MatrixXd& columns);
// A vector as a new (N,) array.
py::array_t<double> Vector(const Eigen::VectorXd& v);

// Sets `field` where a keyword argument was given (None keeps hpn's default, which
// lives in the options struct alone).
template <typename T, typename U>
void SetIfGiven(T& field, const std::optional<U>& value) {
  if (value) field = *value;
}

// nlohmann::json <-> Python (dict, list, str, numbers, None) through the json module.
py::object ToPython(const nlohmann::json& j);
nlohmann::json FromPython(const py::handle& object);

// One dataset, with its flattened table made on first use (fields are views into it).
class PyDataset {
 public:
  explicit PyDataset(Dataset d) : dataset_(std::move(d)) {}

  const Dataset& dataset() const { return dataset_; }
  const TransitionTable& table() const {
    if (!table_) table_ = dataset_.Flatten();
    return *table_;
  }
  // A field as an (N, D) array: the column-major D x N table read as row-major N x D
  // is the transpose without a copy, kept alive by `self`.
  py::array_t<double> Field(const Eigen::MatrixXd TransitionTable::*field, py::handle self) const {
    const Eigen::MatrixXd& m = table().*field;
    return ReadOnly(py::array_t<double>({m.cols(), m.rows()},
                                        {static_cast<py::ssize_t>(sizeof(double) * m.rows()),
                                         static_cast<py::ssize_t>(sizeof(double))},
                                        m.data(), self));
  }
  template <typename T>
  py::array_t<T> Ids(const std::vector<T> TransitionTable::*field, py::handle self) const {
    const std::vector<T>& v = table().*field;
    return ReadOnly(py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), self));
  }

 private:
  Dataset dataset_;
  mutable std::optional<TransitionTable> table_;
};

// A model with the training record its file carries (kept through load and save).
struct PyDynamics {
  models::DynamicsModel model;
  nlohmann::json training;
};
struct PyHabits {
  models::HabitModel model;
  nlohmann::json training;
};

// The binding files' entry points (hpn_module.cc calls each once).
void BindDatasets(py::module_& m);
void BindModels(py::module_& m);
void BindScoring(py::module_& m);

}  // namespace hpn::python

#endif  // HPN_PYTHON_BINDINGS_PY_SUPPORT_H_
