// The Python module `hpn` (its compiled part, hpn._hpn): datasets as numpy arrays.
//
// Arrays are (N, D), one row per transition, in episode order, as numpy users expect;
// hpn stores one sample per column, so each field is one transposed copy when first
// asked for. Errors: hpn::DatasetError becomes hpn.DatasetError (a ValueError) with the
// message the CLI prints after its "hpn <command>: error:" prefix; hpn's argument
// errors (std::invalid_argument, std::domain_error) become ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <optional>
#include <string>

#include "hpn/dataset.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/stack_world.h"
#include "hpn/split.h"

namespace py = pybind11;

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A view into a dataset is not to be written through (the dataset would change under
// its own checks): numpy raises on writes.
template <typename T>
py::array_t<T> ReadOnly(py::array_t<T> a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// One dataset, with its flattened table made on first use (fields are views into it).
class PyDataset {
 public:
  explicit PyDataset(hpn::Dataset d) : dataset_(std::move(d)) {}

  const hpn::Dataset& dataset() const { return dataset_; }
  const hpn::TransitionTable& table() const {
    if (!table_) table_ = dataset_.Flatten();
    return *table_;
  }
  // A field as an (N, D) array: the column-major D x N table read as row-major N x D
  // is the transpose without a copy, kept alive by this object.
  py::array_t<double> Field(const Eigen::MatrixXd hpn::TransitionTable::*field, py::handle self) const {
    const Eigen::MatrixXd& m = table().*field;
    return ReadOnly(py::array_t<double>({m.cols(), m.rows()},
                                        {static_cast<py::ssize_t>(sizeof(double) * m.rows()),
                                         static_cast<py::ssize_t>(sizeof(double))},
                                        m.data(), self));
  }
  template <typename T>
  py::array_t<T> Ids(const std::vector<T> hpn::TransitionTable::*field, py::handle self) const {
    const std::vector<T>& v = table().*field;
    return ReadOnly(py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), self));
  }

 private:
  hpn::Dataset dataset_;
  mutable std::optional<hpn::TransitionTable> table_;
};

// Rows (N, D) of a numpy array as a D x N hpn matrix; `name` for the error.
Eigen::MatrixXd Columns(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows, const char* name,
                        py::ssize_t n) {
  if (rows.ndim() != 2 || rows.shape(0) != n) {
    throw std::invalid_argument(std::string("from_arrays: ") + name + " must be (N, D) with N = " + std::to_string(n) +
                                " rows, one per transition");
  }
  const Eigen::Map<const RowMatrix> m(rows.data(), rows.shape(0), rows.shape(1));
  return m.transpose();
}

PyDataset FromArrays(const py::array_t<double, py::array::c_style | py::array::forcecast>& states,
                     const py::array_t<double, py::array::c_style | py::array::forcecast>& actions,
                     const py::array_t<double, py::array::c_style | py::array::forcecast>& next_states,
                     const py::array_t<double, py::array::c_style | py::array::forcecast>& commands,
                     const std::vector<int>& operator_ids, const std::vector<int64_t>& episode_ids,
                     std::optional<std::vector<int>> task_ids, const std::string& world, double dt,
                     std::optional<std::vector<std::string>> operator_names,
                     std::optional<std::vector<std::string>> task_names) {
  if (states.ndim() != 2) throw std::invalid_argument("from_arrays: states must be (N, D)");
  const py::ssize_t n = states.shape(0);
  const Eigen::MatrixXd z = Columns(states, "states", n), a = Columns(actions, "actions", n),
                        zn = Columns(next_states, "next_states", n), u = Columns(commands, "commands", n);
  const auto check_length = [n](size_t size, const char* name) {
    if (static_cast<py::ssize_t>(size) != n) {
      throw std::invalid_argument(std::string("from_arrays: ") + name + " has " + std::to_string(size) +
                                  " entries, but there are " + std::to_string(n) + " transitions");
    }
  };
  check_length(operator_ids.size(), "operator");
  check_length(episode_ids.size(), "episode");
  if (task_ids) check_length(task_ids->size(), "task");
  hpn::Dataset d;
  hpn::DatasetMetadata& m = d.metadata;
  m.world = world;
  m.dt = dt;
  m.command_level = "oracle";
  const auto names = [](const char* prefix, Eigen::Index count) {
    hpn::NamedDimensions dims;
    for (Eigen::Index i = 0; i < count; ++i) {
      dims.names.push_back(prefix + std::to_string(i));
      dims.units.push_back("");
    }
    return dims;
  };
  m.state = names("z", z.rows());
  m.action = names("a", a.rows());
  m.command = names("u", u.rows());
  int max_operator = -1, max_task = -1;
  for (const int k : operator_ids) max_operator = std::max(max_operator, k);
  if (task_ids) {
    for (const int t : *task_ids) max_task = std::max(max_task, t);
  }
  for (int k = 0; k <= max_operator; ++k) m.operator_names.push_back("op" + std::to_string(k));
  for (int t = 0; t <= std::max(max_task, 0); ++t) m.task_names.push_back("task" + std::to_string(t));
  if (operator_names) m.operator_names = *operator_names;
  if (task_names) m.task_names = *task_names;
  // Episodes are runs of one episode id, in row order.
  for (py::ssize_t first = 0; first < n;) {
    py::ssize_t last = first;
    while (last < n && episode_ids[last] == episode_ids[first]) ++last;
    hpn::Episode e;
    e.episode_id = episode_ids[first];
    e.operator_id = operator_ids[first];
    e.task_id = task_ids ? (*task_ids)[first] : 0;
    e.states = z.middleCols(first, last - first);
    e.actions = a.middleCols(first, last - first);
    e.next_states = zn.middleCols(first, last - first);
    e.commands = u.middleCols(first, last - first);
    for (py::ssize_t t = first; t < last; ++t) {
      if (operator_ids[t] != e.operator_id || (task_ids && (*task_ids)[t] != e.task_id)) {
        throw std::invalid_argument("from_arrays: row " + std::to_string(t) + " of episode " + std::to_string(e.episode_id) +
                                    " has another operator or task than the episode's first row");
      }
      e.steps.push_back(t - first);
      e.phases.push_back(0);
    }
    d.episodes.push_back(std::move(e));
    first = last;
  }
  hpn::ValidateDataset(d, "<from_arrays>");
  return PyDataset(std::move(d));
}

PyDataset Generate(const std::string& world, uint64_t seed, std::optional<int> operators, std::optional<int> tasks,
                   std::optional<int> episodes, std::optional<int> steps) {
  const auto apply = [&](auto& o) {
    if (operators) o.num_operators = *operators;
    if (tasks) o.num_tasks = *tasks;
    if (episodes) o.episodes_per_operator_task = *episodes;
    if (steps) o.steps_per_episode = *steps;
    o.Validate();
  };
  py::gil_scoped_release release;
  if (world == "arm7") {
    hpn::models::Arm7Options o;
    apply(o);
    return PyDataset(hpn::models::GenerateArm7(o, seed));
  }
  if (world == "stack") {
    hpn::models::StackOptions o;
    apply(o);
    return PyDataset(hpn::models::GenerateStack(o, seed));
  }
  throw std::invalid_argument("generate: world is '" + world + "', but must be arm7 or stack");
}

}  // namespace

PYBIND11_MODULE(_hpn, m) {
  m.doc() = "hpn's compiled core: datasets (see the package hpn).";
  py::register_exception<hpn::DatasetError>(m, "DatasetError", PyExc_ValueError);

  py::class_<PyDataset>(m, "Dataset",
                        "A dataset of transitions (z, a, z', u) grouped in episodes. Fields are (N, D) arrays, one row "
                        "per transition in episode order (read-only views).")
      .def_property_readonly("states", [](py::object self) { return self.cast<const PyDataset&>().Field(&hpn::TransitionTable::states, self); })
      .def_property_readonly("actions", [](py::object self) { return self.cast<const PyDataset&>().Field(&hpn::TransitionTable::actions, self); })
      .def_property_readonly("next_states", [](py::object self) { return self.cast<const PyDataset&>().Field(&hpn::TransitionTable::next_states, self); })
      .def_property_readonly("commands", [](py::object self) { return self.cast<const PyDataset&>().Field(&hpn::TransitionTable::commands, self); })
      .def_property_readonly("operator", [](py::object self) { return self.cast<const PyDataset&>().Ids(&hpn::TransitionTable::operator_ids, self); },
                             "operator id of each transition (N,)")
      .def_property_readonly("task", [](py::object self) { return self.cast<const PyDataset&>().Ids(&hpn::TransitionTable::task_ids, self); })
      .def_property_readonly("episode", [](py::object self) { return self.cast<const PyDataset&>().Ids(&hpn::TransitionTable::episode_ids, self); },
                             "episode id of each transition (N,)")
      .def_property_readonly("step", [](py::object self) { return self.cast<const PyDataset&>().Ids(&hpn::TransitionTable::steps, self); })
      .def_property_readonly("num_episodes", [](const PyDataset& d) { return d.dataset().episodes.size(); })
      .def_property_readonly("num_operators", [](const PyDataset& d) { return d.dataset().metadata.num_operators(); })
      .def_property_readonly("world", [](const PyDataset& d) { return d.dataset().metadata.world; })
      .def_property_readonly("seed", [](const PyDataset& d) { return d.dataset().metadata.seed; })
      .def_property_readonly("state_names", [](const PyDataset& d) { return d.dataset().metadata.state.names; })
      .def_property_readonly("action_names", [](const PyDataset& d) { return d.dataset().metadata.action.names; })
      .def_property_readonly("command_names", [](const PyDataset& d) { return d.dataset().metadata.command.names; })
      .def_property_readonly("operator_names", [](const PyDataset& d) { return d.dataset().metadata.operator_names; })
      .def_property_readonly("task_names", [](const PyDataset& d) { return d.dataset().metadata.task_names; })
      .def("__len__", [](const PyDataset& d) { return d.dataset().num_transitions(); })
      .def("__repr__", [](const PyDataset& d) {
        const hpn::Dataset& ds = d.dataset();
        return "<hpn.Dataset " + ds.metadata.world + ": " + std::to_string(ds.num_transitions()) + " transitions, " +
               std::to_string(ds.episodes.size()) + " episodes, " + std::to_string(ds.metadata.num_operators()) +
               " operators>";
      })
      .def("split", [](const PyDataset& d, const std::string& by, double test_fraction, uint64_t seed) {
             const std::map<std::string, hpn::SplitAxis> axes = {
                 {"episode", hpn::SplitAxis::kEpisode}, {"operator", hpn::SplitAxis::kOperator}, {"task", hpn::SplitAxis::kTask}};
             const auto axis = axes.find(by);
             if (axis == axes.end()) throw std::invalid_argument("split: by is '" + by + "', but must be episode, operator or task");
             hpn::DatasetSplit s = hpn::Split(d.dataset(), axis->second, test_fraction, seed);
             return py::make_tuple(PyDataset(std::move(s.train)), PyDataset(std::move(s.test)), s.test_groups);
           },
           py::kw_only(), py::arg("by") = "episode", py::arg("test_fraction") = 0.25, py::arg("seed") = 0,
           "(train, test, test_groups): whole episodes, operators or tasks on the test side, drawn from seed "
           "alone (as hpn's studies split).")
      .def_static("from_arrays", &FromArrays, py::arg("states"), py::arg("actions"), py::arg("next_states"),
                  py::arg("commands"), py::arg("operator"), py::arg("episode"), py::kw_only(),
                  py::arg("task") = py::none(), py::arg("world") = "user", py::arg("dt") = 0.05,
                  py::arg("operator_names") = py::none(), py::arg("task_names") = py::none(),
                  "A dataset from (N, D) arrays, one row per transition; consecutive rows with the same episode id "
                  "are one episode. Raises DatasetError for what hpn's readers refuse (NaN, ids out of range).");

  m.def("read_dataset", [](const std::filesystem::path& path) {
          py::gil_scoped_release release;
          return PyDataset(hpn::ReadDataset(path));
        },
        py::arg("path"), "Reads an hpn dataset (.h5 or .csv).");
  m.def("write_dataset", [](const PyDataset& d, const std::filesystem::path& path) {
          py::gil_scoped_release release;
          hpn::WriteDataset(d.dataset(), path);
        },
        py::arg("dataset"), py::arg("path"), "Writes a dataset (.h5 or .csv), atomically.");
  m.def("generate", &Generate, py::arg("world") = "arm7", py::kw_only(), py::arg("seed") = 0,
        py::arg("operators") = py::none(), py::arg("tasks") = py::none(), py::arg("episodes") = py::none(),
        py::arg("steps") = py::none(),
        "Draws a world's dataset, as hpn generate: world 'arm7' or 'stack'; episodes is per (operator, task).");
}
