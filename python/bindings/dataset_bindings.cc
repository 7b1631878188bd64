// The Python bindings of datasets: hpn.Dataset (fields as (N, D) views), reading,
// writing, drawing a world, a user's own arrays, splits.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <optional>
#include <string>
#include <tuple>

#include "hpn/argument_error.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/robomimic_import.h"
#include "hpn/worlds/world_registry.h"
#include "hpn/split.h"
#include "py_support.h"

namespace hpn::python {

namespace {

PyDataset FromArrays(const DoubleArray& states,
                     const DoubleArray& actions,
                     const DoubleArray& next_states,
                     const DoubleArray& commands,
                     const std::vector<int>& operator_ids, const std::vector<int64_t>& episode_ids,
                     std::optional<std::vector<int>> task_ids, const std::string& world, double dt,
                     std::optional<std::vector<std::string>> operator_names,
                     std::optional<std::vector<std::string>> task_names) {
  // Finiteness is ValidateDataset's, which names the row and episode.
  const Eigen::MatrixXd z = Columns(states, "from_arrays: states", -1, -1, false);
  const py::ssize_t n = z.cols();
  const Eigen::MatrixXd a = Columns(actions, "from_arrays: actions", n, -1, false),
                        zn = Columns(next_states, "from_arrays: next_states", n, -1, false),
                        u = Columns(commands, "from_arrays: commands", n, -1, false);
  const auto check_length = [n](size_t size, const char* name) {
    if (static_cast<py::ssize_t>(size) != n) {
      throw std::invalid_argument(std::string("from_arrays: ") + name + " has " + std::to_string(size) +
                                  " entries, but there are " + std::to_string(n) + " transitions");
    }
  };
  check_length(operator_ids.size(), "operator");
  check_length(episode_ids.size(), "episode");
  if (task_ids) check_length(task_ids->size(), "task");
  Dataset d;
  DatasetMetadata& m = d.metadata;
  m.world = world;
  m.dt = dt;
  m.command_level = "oracle";
  const auto names = [](const char* prefix, Eigen::Index count) {
    NamedDimensions dims;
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
  // Unnamed ids get names 0..max: an id beyond the rows would size the names by its value.
  for (const auto& [what, max, named] : {std::tuple{"operator", max_operator, operator_names.has_value()},
                                         std::tuple{"task", max_task, task_names.has_value()}}) {
    if (!named && max >= n) {
      throw std::invalid_argument(std::string("from_arrays: ") + what + " id " + std::to_string(max) +
                                  " is not below the number of rows (" + std::to_string(n) + "): ids are 0..K-1; " +
                                  "remap them, e.g. numpy.unique(ids, return_inverse=True)[1], or give the names");
    }
  }
  if (operator_names) {
    m.operator_names = *operator_names;
  } else {
    for (int k = 0; k <= max_operator; ++k) m.operator_names.push_back("op" + std::to_string(k));
  }
  if (task_names) {
    m.task_names = *task_names;
  } else {
    for (int t = 0; t <= std::max(max_task, 0); ++t) m.task_names.push_back("task" + std::to_string(t));
  }
  // Episodes are runs of one episode id, in row order.
  for (py::ssize_t first = 0; first < n;) {
    py::ssize_t last = first;
    while (last < n && episode_ids[last] == episode_ids[first]) ++last;
    Episode e;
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
  ValidateDataset(d, "<from_arrays>");
  return PyDataset(std::move(d));
}

// An option's Python keyword: its CLI flag with '_' for '-'.
std::string Keyword(const worlds::WorldOption& option) {
  std::string keyword = option.flag;
  std::replace(keyword.begin(), keyword.end(), '-', '_');
  return keyword;
}

// The world's options from Python keywords (hpn/worlds/world_registry.h), as the CLI's
// flags; a text option's keyword names the file.
nlohmann::json WorldOptions(const std::string& world, const py::kwargs& keywords) {
  const worlds::WorldType& type = worlds::FindWorldType(world);
  nlohmann::json options = nlohmann::json::object();
  for (const auto& [name, value] : keywords) {
    const std::string keyword = py::str(name);
    if (value.is_none()) continue;
    const worlds::WorldOption* option = nullptr;
    for (const worlds::WorldOption& o : type.options) option = Keyword(o) == keyword ? &o : option;
    if (option == nullptr) {
      std::string others;
      for (const std::string& w : worlds::WorldNames()) {
        for (const worlds::WorldOption& o : worlds::FindWorldType(w).options) {
          if (Keyword(o) == keyword) others += (others.empty() ? "" : ", ") + w;
        }
      }
      throw std::invalid_argument("generate: " + keyword + " is not an option of world '" + world + "'" +
                                  (others.empty() ? "" : " (it is an option of " + others + ")"));
    }
    const bool right_type = option->kind == worlds::OptionKind::kInt      ? py::isinstance<py::int_>(value)
                            : option->kind == worlds::OptionKind::kDouble ? py::isinstance<py::float_>(value) ||
                                                                                py::isinstance<py::int_>(value)
                            : option->kind == worlds::OptionKind::kString ? py::isinstance<py::str>(value)
                                                                          : true;
    if (!right_type || py::isinstance<py::bool_>(value)) {
      throw py::type_error("generate: " + keyword + " of world '" + world + "' is " +
                           std::string(py::str(py::type::of(value).attr("__name__"))) + ", but must be " +
                           (option->kind == worlds::OptionKind::kInt ? "an int" : option->kind == worlds::OptionKind::kDouble ? "a number" : "a str"));
    }
    switch (option->kind) {
      case worlds::OptionKind::kInt: options[option->key] = value.cast<int64_t>(); break;
      case worlds::OptionKind::kDouble: options[option->key] = value.cast<double>(); break;
      case worlds::OptionKind::kString: options[option->key] = value.cast<std::string>(); break;
      case worlds::OptionKind::kText: {
        std::ifstream in(value.cast<std::filesystem::path>(), std::ios::binary);
        if (!in) throw std::invalid_argument("generate: " + keyword + " names a file that cannot be opened");
        std::ostringstream text;
        text << in.rdbuf();
        options[option->key] = text.str();
        break;
      }
    }
  }
  return options;
}

// The keywords of every registered world, for the docstring.
std::string WorldKeywords() {
  std::string text;
  for (const std::string& w : worlds::WorldNames()) {
    const worlds::WorldType& type = worlds::FindWorldType(w);
    text += "\n  " + w + ": " + type.summary + ".";
    for (const worlds::WorldOption& o : type.options) text += "\n    " + Keyword(o) + ": " + o.help;
  }
  return text;
}

// operator_from: a demo attribute's name, "mask:TEXT", or a dict {demo: operator}.
PyDataset ImportRobomimicFile(const std::filesystem::path& path, const std::vector<std::string>& state,
                              std::optional<std::vector<std::string>> command, const py::object& operator_from,
                              std::optional<double> dt) {
  RobomimicImport options;
  options.state_keys = state;
  SetIfGiven(options.command_keys, command);
  if (py::isinstance<py::dict>(operator_from)) {
    for (const auto& [demo, op] : operator_from.cast<py::dict>()) {
      options.operator_map[py::str(demo)] = py::str(op);
    }
  } else if (!operator_from.is_none()) {
    if (!py::isinstance<py::str>(operator_from)) {
      throw std::invalid_argument("import_robomimic: operator_from must be a demo attribute's name, 'mask:TEXT' or a dict");
    }
    SetOperatorSource(&options, operator_from.cast<std::string>());
  }
  options.dt = dt;
  py::gil_scoped_release release;
  try {
    return PyDataset(ImportRobomimic(path, options));
  } catch (const hpn::DatasetError& e) {
    // The library says what is missing; the keyword that gives it is Python's to name.
    if (e.kind() == hpn::DatasetErrorKind::kMissingField && e.where().field.ends_with("control_freq")) {
      throw hpn::DatasetError(e.kind(), e.where(), "the file does not say the time step", "pass dt=SECONDS");
    }
    throw;
  }
}

}  // namespace

void BindDatasets(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset",
                        "A dataset of transitions (z, a, z', u) grouped in episodes. Fields are (N, D) arrays, one row "
                        "per transition in episode order (read-only views).")
      .def_property_readonly("states", [](py::object self) { return self.cast<const PyDataset&>().Field(&TransitionTable::states, self); })
      .def_property_readonly("actions", [](py::object self) { return self.cast<const PyDataset&>().Field(&TransitionTable::actions, self); })
      .def_property_readonly("next_states", [](py::object self) { return self.cast<const PyDataset&>().Field(&TransitionTable::next_states, self); })
      .def_property_readonly("commands", [](py::object self) { return self.cast<const PyDataset&>().Field(&TransitionTable::commands, self); })
      .def_property_readonly("operator", [](py::object self) { return self.cast<const PyDataset&>().Ids(&TransitionTable::operator_ids, self); },
                             "operator id of each transition (N,)")
      .def_property_readonly("task", [](py::object self) { return self.cast<const PyDataset&>().Ids(&TransitionTable::task_ids, self); })
      .def_property_readonly("episode", [](py::object self) { return self.cast<const PyDataset&>().Ids(&TransitionTable::episode_ids, self); },
                             "episode id of each transition (N,)")
      .def_property_readonly("step", [](py::object self) { return self.cast<const PyDataset&>().Ids(&TransitionTable::steps, self); })
      .def_property_readonly("num_episodes", [](const PyDataset& d) { return d.dataset().episodes.size(); })
      .def_property_readonly("num_operators", [](const PyDataset& d) { return d.dataset().metadata.num_operators(); })
      .def_property_readonly("world", [](const PyDataset& d) { return d.dataset().metadata.world; })
      .def_property_readonly("seed", [](const PyDataset& d) { return d.dataset().metadata.seed; })
      .def_property_readonly(
          "world_config",
          [](const PyDataset& d) -> py::object {
            const std::string& text = d.dataset().metadata.world_config_json;
            if (text.empty()) return py::none();
            return py::module_::import("json").attr("loads")(text);
          },
          "The world's options as generated (arm7: preset, habit_preset, habits, tasks, physics), a dict; None if "
          "the file has none")
      .def_property_readonly("state_names", [](const PyDataset& d) { return d.dataset().metadata.state.names; })
      .def_property_readonly("action_names", [](const PyDataset& d) { return d.dataset().metadata.action.names; })
      .def_property_readonly("command_names", [](const PyDataset& d) { return d.dataset().metadata.command.names; })
      .def_property_readonly("operator_names", [](const PyDataset& d) { return d.dataset().metadata.operator_names; })
      .def_property_readonly("task_names", [](const PyDataset& d) { return d.dataset().metadata.task_names; })
      .def_property_readonly("masks", [](const PyDataset& d) { return d.dataset().metadata.masks; },
                             "named subsets of the episodes (robomimic's filter keys): {name: [episode ids]}")
      .def("with_masks", [](const PyDataset& d, const std::map<std::string, std::vector<int64_t>>& masks) {
             Dataset out = d.dataset();
             out.metadata.masks = masks;
             ValidateDataset(out, "<with_masks>");
             return PyDataset(std::move(out));
           }, py::arg("masks"),
           "A copy whose masks are {name: [episode ids]} (written as the file's mask/ group, e.g. train / valid "
           "for robomimic's tools).")
      .def("__len__", [](const PyDataset& d) { return d.dataset().num_transitions(); })
      .def("__repr__", [](const PyDataset& d) {
        const Dataset& ds = d.dataset();
        return "<hpn.Dataset " + ds.metadata.world + ": " + std::to_string(ds.num_transitions()) + " transitions, " +
               std::to_string(ds.episodes.size()) + " episodes, " + std::to_string(ds.metadata.num_operators()) +
               " operators>";
      })
      .def("split", [](const PyDataset& d, const std::string& by, double test_fraction, uint64_t seed) {
             const std::map<std::string, SplitAxis> axes = {
                 {"episode", SplitAxis::kEpisode}, {"operator", SplitAxis::kOperator}, {"task", SplitAxis::kTask}};
             const auto axis = axes.find(by);
             if (axis == axes.end()) throw std::invalid_argument("split: by is '" + by + "', but must be episode, operator or task");
             DatasetSplit s = Split(d.dataset(), axis->second, test_fraction, seed);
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
          return PyDataset(ReadDataset(path));
        },
        py::arg("path"), "Reads an hpn dataset (.h5 or .csv).");
  m.def("write_dataset", [](const PyDataset& d, const std::filesystem::path& path) {
          py::gil_scoped_release release;
          WriteDataset(d.dataset(), path);
        },
        py::arg("dataset"), py::arg("path"), "Writes a dataset (.h5 or .csv), atomically.");
  m.def("import_robomimic", &ImportRobomimicFile, py::arg("path"), py::kw_only(), py::arg("state"),
        py::arg("command") = py::none(), py::arg("operator_from") = py::none(), py::arg("dt") = py::none(),
        "A robomimic dataset as an hpn dataset, as hpn import robomimic: state and command are lists of demo "
        "keys (\"obs/robot0_joint_pos\"); without command, u = [1]; operator_from is a demo attribute, "
        "\"mask:TEXT\" (the filter keys containing TEXT) or a dict {demo: operator}; dt defaults to 1 / "
        "env_args' control_freq.");
  static const std::string generate_doc =
      "Draws a world's dataset, as hpn generate: world names a registered world, seed every random choice; "
      "each other keyword is one of the world's options (hpn generate's flag with _ for -; None keeps the "
      "default), e.g. episodes per (operator, task), arm7's preset ('default', 'droid-like') and habit_preset "
      "('distinct', 'subtle'). The worlds and their keywords:" + WorldKeywords();
  m.def(
      "generate",
      [](const std::string& world, uint64_t seed, const py::kwargs& keywords) {
        std::unique_ptr<worlds::World> w;
        try {
          w = worlds::MakeWorld(world, WorldOptions(world, keywords));
        } catch (const ArgumentError& e) {
          // The world names its option; the caller typed the keyword.
          for (const worlds::WorldOption& o : worlds::FindWorldType(world).options) {
            if (o.key == e.argument()) throw std::invalid_argument("generate: " + Keyword(o) + " " + e.detail());
          }
          throw;
        }
        py::gil_scoped_release release;
        return PyDataset(w->Generate(seed));
      },
      py::arg("world") = "arm7", py::kw_only(), py::arg("seed") = 0, generate_doc.c_str());
}

}  // namespace hpn::python
