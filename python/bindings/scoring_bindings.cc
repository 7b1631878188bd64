// The Python bindings of reverse scoring: hpn's own scorer on hpn models (the report of
// `hpn score` as a dict) and the posterior metrics of log-likelihoods a caller computed
// with any model (hpn/studies/posterior_metrics.h). The Python package's wrappers
// (python/hpn/__init__.py) take paths or objects and label arrays.
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "hpn/inference/candidates.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/model_io.h"
#include "hpn/studies/posterior_metrics.h"
#include "hpn/studies/progress_bars.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "hpn/argument_error.h"
#include "hpn/studies/scoring_option_table.h"
#include "py_support.h"

namespace hpn::python {

namespace {

using IntArray = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;

// A scoring row's Python keyword: the flag's name with '_' for '-' ("lambda" is a Python
// word: "lam").
std::string Keyword(const studies::ScoringOption& o) {
  std::string name = o.name;
  if (name == "lambda") return "lam";
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

// The name of a value's type, for a TypeError.
std::string TypeName(const py::handle& value) { return py::str(value.get_type().attr("__name__")); }

// One keyword's value into its row's target, refusing a value of the wrong type: an int
// option takes an integer (numpy's too, not a bool), a number option any real number, the
// text options a str (the generators also a sequence of names).
void SetValue(const studies::ScoringOption& o, const studies::ScoringTargets& to, const py::handle& value,
              const std::string& function) {
  const std::string where = function + "() argument '" + Keyword(o) + "'";
  const bool is_bool = py::isinstance<py::bool_>(value) || TypeName(value) == "bool_";
  std::visit(
      [&](auto target) {
        auto* field = target(to);
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, std::string>) {
          if (py::isinstance<py::str>(value)) {
            *field = value.cast<std::string>();
          } else if (std::string(o.name) == "generators" && py::isinstance<py::sequence>(value) &&
                     !py::isinstance<py::bytes>(value) && !py::isinstance<py::bytearray>(value)) {
            std::string joined;  // generators=["dataset", "shuffled"]
            for (const py::handle item : value.cast<py::sequence>()) {
              if (!py::isinstance<py::str>(item)) throw py::type_error(where + " must hold str, not " + TypeName(item));
              joined += (joined.empty() ? "" : ",") + item.cast<std::string>();
            }
            *field = joined;
          } else {
            throw py::type_error(where + " must be a str, not " + TypeName(value));
          }
        } else if constexpr (std::is_same_v<T, int>) {
          if (is_bool || !py::hasattr(value, "__index__")) {
            throw py::type_error(where + " must be an int, not " + TypeName(value));
          }
          PyObject* index = PyNumber_Index(value.ptr());
          if (index == nullptr) throw py::error_already_set();
          int overflow = 0;
          const long long v = PyLong_AsLongLongAndOverflow(index, &overflow);
          Py_DECREF(index);
          if (overflow != 0 || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            throw py::value_error(function + ": " + Keyword(o) + " is " + std::string(py::str(value)) +
                                  ", beyond an int's range");
          }
          *field = static_cast<int>(v);
        } else {
          if (is_bool || py::isinstance<py::str>(value) || !py::hasattr(value, "__float__")) {
            throw py::type_error(where + " must be a number, not " + TypeName(value));
          }
          const double v = PyFloat_AsDouble(value.ptr());  // through __float__ (numpy's scalars)
          if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
          *field = v;
        }
      },
      o.target);
}

// hpn score's options from keyword arguments: the library's scoring option table (the
// tool's flags come from it too), its defaults and checks. An unknown keyword or a value of
// the wrong type is a TypeError, a value the checks refuse a ValueError naming the keyword.
inference::ReverseScoringOptions ScoringOptions(const py::dict& given, studies::IntervalOptions* intervals,
                                                const std::string& function) {
  inference::ReverseScoringOptions options;
  studies::IntervalOptions unused;
  std::string generators = studies::kDefaultGenerators, precision = studies::kDefaultPrecision;
  const studies::ScoringTargets to{&options, intervals ? intervals : &unused, &generators, &precision};
  const auto& table = studies::ScoringOptionTable();
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    // "lambda" is a Python word: the keyword is lam, and **{"lambda": x} is taken too.
    const auto row = std::find_if(table.begin(), table.end(),
                                  [&](const auto& o) { return Keyword(o) == name || o.name == name; });
    if (row == table.end()) {
      std::string known;
      for (const auto& o : table) known += (known.empty() ? "" : ", ") + Keyword(o);
      throw py::type_error(function + "() got an unexpected keyword argument '" + name + "' (its scoring options: " +
                           known + ")");
    }
    SetValue(*row, to, value, function);
  }
  try {
    studies::ApplyScoringOptions(to);
  } catch (const ArgumentError& e) {
    const auto row = std::find_if(table.begin(), table.end(), [&](const auto& o) {
      return !e.argument().empty() && (e.argument() == o.field || e.argument() == o.name);
    });
    throw py::value_error(function + ": " + (row == table.end() ? e.message() : Keyword(*row) + " " + e.detail()));
  }
  return options;
}

// The table as Python sees it: keyword, default, help, for hpn.score's signature.
py::list ScoringKeywords() {
  inference::ReverseScoringOptions options;
  studies::IntervalOptions intervals;
  std::string generators = studies::kDefaultGenerators, precision = studies::kDefaultPrecision;
  const studies::ScoringTargets to{&options, &intervals, &generators, &precision};
  py::list rows;
  for (const studies::ScoringOption& o : studies::ScoringOptionTable()) {
    py::object value = std::visit([&](auto target) { return py::cast(*target(to)); }, o.target);
    rows.append(py::make_tuple(Keyword(o), value, o.help));
  }
  return rows;
}

py::object Score(const PyDataset& data, const PyDynamics& dynamics, const PyHabits& habits,
                 const std::optional<PyHabits>& pooled, const std::map<std::string, std::string>& sources,
                 const std::vector<uint64_t>& seeds, const py::dict& given, bool quiet) {
  studies::IntervalOptions intervals;
  inference::ReverseScoringOptions options = ScoringOptions(given, &intervals, "score");
  const auto prior_path = sources.find("state_prior");
  std::optional<densities::StateDensity> state_prior;
  if (prior_path != sources.end() && !prior_path->second.empty()) {
    state_prior = models::LoadStateDensity(prior_path->second);
    options.state_prior = &*state_prior;
  }
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    studies::ProgressBars bars(!quiet);
    std::optional<inference::HabitsView> pooled_view;
    if (pooled) pooled_view = pooled->model;
    report = studies::ScoreOverSeeds({dynamics.model, habits.model, pooled_view}, data.dataset(), options, seeds,
                                     intervals, bars.Context("python hpn.score"))
                 .report;
  }
  nlohmann::json& config = report["config"];
  for (const char* key : {"data", "dynamics", "habits", "pooled_habits"}) {
    const auto it = sources.find(key);
    config[key] = it == sources.end() ? std::string() : it->second;
  }
  config["physics"] = "gaussian";
  studies::RecordScoringModels(config, habits.model, pooled ? &pooled->model : nullptr,
                           prior_path == sources.end() ? std::string() : prior_path->second);
  return ToPython(report);
}

// The candidate sets hpn score draws for `seed` (DrawTrials), as arrays: states (T, M,
// dim z), actions (T, M, dim a), true_index, generator labels (the truth's "truth"),
// and each trial's target row, successor, command, operator and episode.
py::dict DrawCandidates(const PyDataset& data, const PyDynamics& dynamics, const std::optional<PyHabits>& pooled,
                        uint64_t seed, const py::dict& given) {
  inference::ReverseScoringOptions options = ScoringOptions(given, nullptr, "draw_candidates");
  options.seed = seed;
  const TransitionTable& table = data.table();
  std::optional<inference::HabitsView> pooled_view;
  if (pooled) pooled_view = pooled->model;
  inference::DrawnTrials drawn;
  {
    py::gil_scoped_release release;
    const inference::CandidateSampler sampler(table, dynamics.model, pooled_view,
                                              inference::ActionGuess::FromMetadata(data.dataset().metadata),
                                              options.candidates);
    drawn = inference::DrawTrials(sampler, table.size(), options);
  }
  const auto t_count = static_cast<py::ssize_t>(drawn.sets.size());
  py::ssize_t m_count = 0;
  for (const inference::CandidateSet& set : drawn.sets) m_count = std::max<py::ssize_t>(m_count, set.size());
  for (size_t t = 0; t < drawn.sets.size(); ++t) {
    if (drawn.sets[t].size() != m_count) {
      throw std::invalid_argument("draw_candidates: trial " + std::to_string(t) + "'s set has " +
                                  std::to_string(drawn.sets[t].size()) + " candidates, not " + std::to_string(m_count) +
                                  " (neighbours slots left empty): draw without the neighbours generator");
    }
  }
  const py::ssize_t dz = table.states.rows(), da = table.actions.rows();
  py::array_t<double> states({t_count, m_count, dz}), actions({t_count, m_count, da});
  py::array_t<int64_t> true_index(t_count), target(t_count);
  py::list labels;
  auto z = states.mutable_unchecked<3>();
  auto a = actions.mutable_unchecked<3>();
  for (py::ssize_t t = 0; t < t_count; ++t) {
    const inference::CandidateSet& set = drawn.sets[t];
    py::list row;
    for (py::ssize_t m = 0; m < m_count; ++m) {
      for (py::ssize_t i = 0; i < dz; ++i) z(t, m, i) = set.states(i, m);
      for (py::ssize_t i = 0; i < da; ++i) a(t, m, i) = set.actions(i, m);
      row.append(set.sources[m] < 0 ? std::string("truth")
                                    : std::string(ToString(static_cast<inference::CandidateGenerator>(set.sources[m]))));
    }
    labels.append(row);
    true_index.mutable_at(t) = set.true_index;
    target.mutable_at(t) = drawn.targets[t];
  }
  py::dict out;
  out["states"] = states;
  out["actions"] = actions;
  out["true_index"] = true_index;
  out["generator"] = py::module_::import("numpy").attr("array")(labels);
  out["target"] = target;
  return out;
}

// posterior_metrics' arrays ((T, M), (T, M, K), (T,), ...) as one CandidateScores per
// trial (habit K x M), shapes checked first.
py::object PosteriorMetrics(const DoubleArray& log_physics, const DoubleArray& log_habit, const IntArray& true_index,
                            const IntArray& operator_ids, const std::optional<DoubleArray>& log_pooled,
                            const std::optional<DoubleArray>& mahalanobis2, const std::optional<IntArray>& generator,
                            const std::vector<std::string>& generator_names, const std::optional<IntArray>& episode,
                            std::optional<double> lam, std::optional<int> state_dim,
                            std::optional<double> feasible_probability, std::optional<int> bootstrap,
                            std::optional<double> interval_level) {
  const auto shape = [](const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  };
  if (log_physics.ndim() != 2) {
    throw std::invalid_argument("posterior_metrics: log_physics is " + shape(log_physics) +
                                ", but must be (T, M): trials x candidates");
  }
  const py::ssize_t t_count = log_physics.shape(0), m_count = log_physics.shape(1);
  if (log_habit.ndim() != 3 || log_habit.shape(0) != t_count || log_habit.shape(1) != m_count) {
    throw std::invalid_argument("posterior_metrics: log_habit is " + shape(log_habit) + ", but must be (" +
                                std::to_string(t_count) + ", " + std::to_string(m_count) +
                                ", K): trials x candidates x operators");
  }
  const auto check_matrix = [&](const std::optional<py::array>& a, const char* name) {
    if (a && (a->ndim() != 2 || a->shape(0) != t_count || a->shape(1) != m_count)) {
      throw std::invalid_argument(std::string("posterior_metrics: ") + name + " is " + shape(*a) + ", but must be (" +
                                  std::to_string(t_count) + ", " + std::to_string(m_count) + ") like log_physics");
    }
  };
  const auto check_vector = [&](const std::optional<py::array>& a, const char* name) {
    if (a && (a->ndim() != 1 || a->shape(0) != t_count)) {
      throw std::invalid_argument(std::string("posterior_metrics: ") + name + " is " + shape(*a) + ", but must be (" +
                                  std::to_string(t_count) + ",): one per trial");
    }
  };
  check_vector(true_index, "true_index");
  check_vector(operator_ids, "operator");
  check_matrix(log_pooled ? std::optional<py::array>(*log_pooled) : std::nullopt, "log_pooled");
  check_matrix(mahalanobis2 ? std::optional<py::array>(*mahalanobis2) : std::nullopt, "mahalanobis2");
  check_matrix(generator ? std::optional<py::array>(*generator) : std::nullopt, "generator");
  check_vector(episode ? std::optional<py::array>(*episode) : std::nullopt, "episode");
  if (mahalanobis2 && !state_dim) {
    throw std::invalid_argument("posterior_metrics: mahalanobis2 needs state_dim (dim z, F's chi-square degrees of freedom)");
  }

  const py::ssize_t k_count = log_habit.shape(2);
  studies::GivenScores given;
  given.trials.resize(t_count);
  const auto physics = log_physics.unchecked<2>();
  const auto habit = log_habit.unchecked<3>();
  for (py::ssize_t t = 0; t < t_count; ++t) {
    inference::CandidateScores& s = given.trials[t];
    s.physics.resize(m_count);
    s.habit.resize(k_count, m_count);
    for (py::ssize_t m = 0; m < m_count; ++m) {
      s.physics[m] = physics(t, m);
      for (py::ssize_t k = 0; k < k_count; ++k) s.habit(k, m) = habit(t, m, k);
    }
    if (log_pooled) {
      const auto pooled = log_pooled->unchecked<2>();
      s.pooled.resize(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) s.pooled[m] = pooled(t, m);
    }
    if (mahalanobis2) {
      const auto d2 = mahalanobis2->unchecked<2>();
      s.mahalanobis2.resize(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) s.mahalanobis2[m] = d2(t, m);
    }
    given.true_index.push_back(static_cast<int>(true_index.at(t)));
    given.operator_ids.push_back(static_cast<int>(operator_ids.at(t)));
    if (episode) given.episode_ids.push_back(episode->at(t));
    if (generator) {
      std::vector<int> slots(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) slots[m] = static_cast<int>(generator->at(t, m));
      given.generators.push_back(std::move(slots));
    }
  }
  given.generator_names = generator_names;
  given.state_dim = state_dim.value_or(0);
  studies::PosteriorMetricsOptions options;
  SetIfGiven(options.lambda, lam);
  SetIfGiven(options.feasible_probability, feasible_probability);
  SetIfGiven(options.intervals.resamples, bootstrap);
  SetIfGiven(options.intervals.level, interval_level);
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    report = studies::PosteriorMetrics(given, options);
  }
  return ToPython(report);
}

}  // namespace

void BindScoring(py::module_& m) {
  m.def("_score", &Score, py::arg("data"), py::arg("dynamics"), py::arg("habits"), py::arg("pooled"),
        py::arg("sources"), py::arg("seeds"), py::arg("options"), py::arg("quiet"));
  m.def("_scoring_keywords", &ScoringKeywords);
  m.def("_draw_candidates", &DrawCandidates, py::arg("data"), py::arg("dynamics"), py::arg("pooled"),
        py::arg("seed"), py::arg("options"));
  m.def("_posterior_metrics", &PosteriorMetrics, py::arg("log_physics"), py::arg("log_habit"), py::arg("true_index"),
        py::arg("operator"), py::arg("log_pooled"), py::arg("mahalanobis2"), py::arg("generator"),
        py::arg("generator_names"), py::arg("episode"), py::arg("lam"), py::arg("state_dim"),
        py::arg("feasible_probability"), py::arg("bootstrap"), py::arg("interval_level"));
}

}  // namespace hpn::python
